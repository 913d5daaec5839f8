// Files and sharing: the examples menu, Import / Export of the CLI's problem file, the share
// link (`#scene=...`, state.js) and a fragment on load or change, the trajectory exports.
import { SCENES } from '../scenes.js';
import { decodeFragment, encodeFragment, parseProblemText } from '../state.js';
import { trajectoryCsv, trajectoryJson } from '../format.js';
import { resultSegments } from './results.js';
import { $, copyText, download, el } from './dom.js';

/** The share link of a scene: the page's address without its fragment, then the scene's. */
export const shareUrl = (href, problem, hidden) => `${String(href).split('#')[0]}${encodeFragment(problem, { hide: [...hidden] })}`;

/** The banner for a link that cannot be read (at start the worked example is loaded, unsolved). */
export const badLinkReason = (error, atStart) => `${error}. ${atStart ? 'The paper\'s worked example is loaded instead, not solved yet: press Solve or pick an example.' : 'The scene on the page is unchanged.'}`;

/** The problem file as exported (the CLI reads it back). */
export const problemFileText = (problem) => `${JSON.stringify(problem, null, 2)}\n`;

export class Files {
  /** `page` gives scene, results, solver, setProblem(problem, options). */
  constructor(page) {
    this.page = page;
    const examples = $('examples');
    examples.replaceChildren(el('option', { value: '', text: '(your scene)' }), ...SCENES.map((s) => el('option', { value: s.name, text: s.label })));
    examples.addEventListener('change', () => {
      const s = SCENES.find((x) => x.name === examples.value);
      if (s) page.setProblem(structuredClone(s.problem));
    });
    window.addEventListener('hashchange', () => this.loadFragment());
    $('import').addEventListener('click', () => $('import-file').click());
    $('import-file').addEventListener('change', () => this.importFile());
    $('export').addEventListener('click', () => download('scene.json', problemFileText(page.scene.problem)));
    $('share').addEventListener('click', async () => {
      const url = shareUrl(location.href, page.scene.problem, page.scene.hidden);
      history.replaceState(null, '', url);
      const ok = await copyText(url, $('share'));
      $('status').textContent = ok ? 'the link is copied (and in the address bar)' : 'the link is in the address bar';
    });
    $('export-traj').addEventListener('click', () => download('trajectory.json', trajectoryJson(resultSegments(page.results.result))));
    $('export-csv').addEventListener('click', () => download('trajectory.csv', trajectoryCsv(resultSegments(page.results.result), page.scene.variables()), 'text/csv'));
    $('copy-result').addEventListener('click', () => copyText(JSON.stringify(page.results.result?.reply ?? null, null, 2), $('copy-result')));
  }

  /** The user's scene now (an edit): the menu must not keep naming the example. */
  unnameExample() {
    // Choosing that example again must fire a change and reload it; a select does not fire for its own value.
    if ($('examples').value) $('examples').value = '';
  }

  /** Loads the first example (the page's default scene). */
  loadDefault(options) {
    $('examples').value = SCENES[0].name;
    this.page.setProblem(structuredClone(SCENES[0].problem), options);
  }

  /** Loads the scene of the address's fragment; false when it has none. */
  loadFragment({ atStart = false } = {}) {
    const { results } = this.page;
    const f = decodeFragment(location.hash);
    if (f.error) {
      if (atStart) {
        // Not the default example solved as if nothing were wrong (a teacher's broken link used
        // to open as "feasible"): the example is there to edit, unsolved, under the error.
        this.page.solver.forget();
        this.loadDefault({ solve: false });
      } else {
        results.clearCanvas();
      }
      results.setVerdict('error', 'bad link', badLinkReason(f.error, atStart));
      results.setTiming('');
      return true;
    }
    if (f.problem) {
      $('examples').value = '';
      this.page.setProblem(f.problem, { hide: f.hide });
      return true;
    }
    return false;
  }

  async importFile() {
    const file = $('import-file').files?.[0];
    if (!file) return;
    const parsed = parseProblemText(await file.text());
    $('import-file').value = '';
    if (parsed.error) {
      this.page.results.setVerdict('error', 'import failed', `${file.name}: ${parsed.error}. The scene on the page is unchanged.`);
      this.page.results.setTiming('');
      return;
    }
    $('examples').value = '';
    this.page.setProblem(parsed.problem);
    $('status').textContent = `imported ${file.name}`;
  }
}
