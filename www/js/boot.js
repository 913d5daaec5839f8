// Starts the solver worker as soon as the document is parsed, before the page's own modules have
// loaded, so the wasm is fetched and compiled meanwhile. The first SolverClient adopts this
// worker (client.js) and replays what it said in the meantime. No imports: this runs first.
const worker = new Worker(new URL('./worker.js', import.meta.url), { type: 'module' });
const events = [];
const keep = (event) => {
  // An early error is handled (and reported) by the client when it adopts the worker.
  if (event.type === 'error') event.preventDefault();
  events.push(event);
};
for (const type of ['message', 'error', 'messageerror']) worker.addEventListener(type, keep);
globalThis.qeplanBootWorker = {
  worker,
  /** Hands the worker over: stops buffering and returns the events so far, in order. */
  adopt() {
    for (const type of ['message', 'error', 'messageerror']) worker.removeEventListener(type, keep);
    delete globalThis.qeplanBootWorker;
    return events;
  },
};
