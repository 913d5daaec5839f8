// Embeds live qeplan checkers in any page:
//   <script type="module" src="PATH/TO/www/embed.js"></script>
//   <div data-qeplan="scene.json" data-height="600" data-title="Figure 3"></div>
// Each div becomes an iframe of this directory's index.html with the scene in its fragment and
// the embed flag (no editing chrome; the scene is solved at once and points can still be dragged).
// The scene URL is resolved against the embedding page; the checker's own files against this
// script, so the two may live in different directories. Needs no special server headers (the
// wasm is single-threaded: no SharedArrayBuffer, no cross-origin isolation).
import { encodeFragment, parseProblemText } from './js/state.js';

const checker = new URL('./index.html', import.meta.url);
// The iframe's height: data-height (CSS pixels, 200 to 5000) or this default. The checker fills
// it (compact: the canvas beside the verdict and the plots); it used to grow itself to its
// content, 1.2-1.3k px at 1280 px wide, overriding data-height.
export const DEFAULT_HEIGHT = 480;
export const embedHeight = (text) => (Number(text) > 0 ? Math.min(Math.max(Number(text), 200), 5000) : DEFAULT_HEIGHT);

async function mount(div) {
  const say = (text) => { const p = document.createElement('p'); p.textContent = text; div.replaceChildren(p); };
  let problem;
  try {
    const res = await fetch(new URL(div.dataset.qeplan, document.baseURI));
    if (!res.ok) throw new Error(`HTTP ${res.status}`);
    const parsed = parseProblemText(await res.text());
    if (parsed.error) throw new Error(parsed.error);
    problem = parsed.problem;
  } catch (e) {
    say(`qeplan: could not load the scene ${div.dataset.qeplan}: ${e.message}`);
    return;
  }
  const iframe = document.createElement('iframe');
  iframe.title = div.dataset.title || 'qeplan: an exact motion-planning feasibility check';
  iframe.src = checker.href + encodeFragment(problem, { embed: true });
  iframe.style.width = '100%';
  iframe.style.boxSizing = 'border-box';
  iframe.style.border = '1px solid #d4d8dc';
  iframe.style.borderRadius = '6px';
  iframe.style.height = `${embedHeight(div.dataset.height)}px`;
  div.replaceChildren(iframe);
}

if (typeof document !== 'undefined') for (const div of document.querySelectorAll('[data-qeplan]')) mount(div);
