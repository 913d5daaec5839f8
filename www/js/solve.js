// When the scene is solved: one solve at a time in the worker, the latest request waiting for
// it (a full solve outranks a live one), nothing before the solver is ready and the page has
// started. No DOM: the page gives the client and what to do around each solve (tested with a
// fake client in node --test).

export class SolveQueue {
  /**
   * `client.request(op, request)` -> Promise<{result, ms}>; `build(kind)` -> {op, request} for
   * the scene as it is now; `onStart(kind)`; `onStop()` when the worker has answered, before
   * the next solve starts; then `onDone({op, reply, ms, request, t0, kind})` or
   * `onFail(error, t0)`, and `onSettled(seq)`; `now()` in ms.
   */
  constructor({ client, build, onStart = () => {}, onStop = () => {}, onDone = () => {}, onFail = () => {}, onSettled = () => {}, now = () => performance.now() }) {
    Object.assign(this, { client, build, onStart, onStop, onDone, onFail, onSettled, now });
    this.ready = false;
    // False until the page has run to the end: the boot worker may be ready before the page's
    // bindings exist (a solve started then failed on them), so solves wait for the start.
    this.started = false;
    this.pending = true; // a solve is owed once ready and started
    this.inflight = null; // {kind, t0}
    this.queued = null; // 'live' | 'full'
    this.seq = 0;
  }

  /** The solver is (not) ready; a solve owed meanwhile starts now. */
  setReady(on) {
    this.ready = on;
    if (on && this.pending && this.started) this.request('full');
  }
  /** The page has started; a solve owed meanwhile starts now. */
  start() {
    this.started = true;
    if (this.ready && this.pending) this.request('full');
  }
  /** No solve is owed (a broken link leaves the example unsolved). */
  forget() { this.pending = false; }
  /** Drops the solve waiting (before a cancel). */
  dropQueued() { this.queued = null; }
  busy() { return this.inflight !== null; }

  /** Asks for a solve; one asked while another runs waits for it (latest wins; full outranks live). */
  request(kind) {
    if (!this.ready || !this.started) { this.pending = true; return; }
    this.pending = false;
    if (this.inflight) { this.queued = this.queued === 'full' || kind === 'full' ? 'full' : 'live'; return; }
    this.run(kind);
  }

  async run(kind) {
    const { op, request } = this.build(kind);
    const mine = ++this.seq;
    const t0 = this.now();
    this.inflight = { kind, t0 };
    this.onStart(kind);
    let answer = null;
    let failure = null;
    try {
      answer = await this.client.request(op, request);
    } catch (error) {
      failure = error;
    }
    this.inflight = null;
    this.onStop();
    // Start the next solve (latest wins) before drawing this one, so the worker computes while
    // the page draws: that is what keeps a drag at tens of verdicts per second.
    const next = this.queued;
    this.queued = null;
    if (next) this.request(next);
    if (failure) this.onFail(failure, t0);
    else this.onDone({ op, reply: answer.result, ms: answer.ms, request, t0, kind });
    this.onSettled(mine);
  }
}
