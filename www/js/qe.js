// The QE console's request and reply handling, kept pure so node --test checks it.
// The qe request is gaining `method`, `answer` and `generic`; a solver build that does not know
// them refuses the request with `invalid_input` "unknown field". `decideWith` sends them, and on
// that refusal remembers it and sends the request without them.

export const DEFAULT_EXTRAS = Object.freeze({ method: 'auto', answer: false, generic: false });

/**
 * Decides `formula` through `send(request) -> Promise<reply>`; `state.extras` is null (not known
 * yet), true or false (whether this build takes the new fields) and is updated. Resolves with
 * {reply, note}; `note` says when the options could not be sent. Rejects as `send` does otherwise.
 */
export async function decideWith(send, formula, extras, state) {
  const base = { formula };
  if (state.extras !== false) {
    try {
      const reply = await send({ ...base, ...extras });
      state.extras = true;
      return { reply, note: null };
    } catch (error) {
      const e = error?.apiError ?? error ?? {};
      if (!(e.code === 'invalid_input' && /unknown field/.test(String(e.message ?? '')))) throw error;
      state.extras = false;
    }
  }
  const reply = await send(base);
  const asked = extras.method !== DEFAULT_EXTRAS.method || extras.answer || extras.generic;
  return { reply, note: asked ? 'this solver build does not take method, answer or generic yet: decided with its defaults' : null };
}

/** The detail lines of a qe reply (today's fields, and the new ones when present). */
export function qeDetails(r) {
  const items = [];
  const w = r?.witness;
  if (w && typeof w === 'object') items.push(`${w.kind}: ${w.variable} = ${w.exact}${w.approx && w.approx !== w.exact ? ` (≈ ${w.approx})` : ''}`);
  for (const a of Array.isArray(r?.answers) ? r.answers : []) {
    const values = (Array.isArray(a?.values) ? a.values : []).map((v) => `${v?.variable} = ${v?.value}`).join(', ');
    items.push(`answer${a?.guard && a.guard !== 'true' ? ` when ${a.guard}` : ''}: ${values || '(none)'}`);
  }
  for (const a of Array.isArray(r?.assumptions) ? r.assumptions : []) items.push(`assuming ${a}`);
  if (Array.isArray(r?.point)) items.push(`point: ${r.point.map((p) => `${p?.variable} = ${p?.exact}${p?.approx && p.approx !== p.exact ? ` (≈ ${p.approx})` : ''}`).join(', ')}`);
  if (r?.method) items.push(`method: ${r.method}`);
  if (Number.isFinite(r?.steps)) items.push(`${r.steps} steps`);
  return items;
}
