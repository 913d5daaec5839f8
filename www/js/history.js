// Undo and redo of scene edits: a list of snapshots (each the scene's problem and hidden
// obstacles as JSON text, so a snapshot can never share objects with the live scene). No DOM:
// tested with node --test.
//
// Every edit records the state after it. Edits of one kind that follow each other quickly (the
// keystrokes typed into one field: same `key` within `coalesceMs`) make one step, so undo takes
// back a word, not a letter; a drag records once, when it ends.

export class History {
  constructor(state, { limit = 200, coalesceMs = 1200 } = {}) {
    this.limit = limit;
    this.coalesceMs = coalesceMs;
    this.reset(state);
  }
  /** A new starting point (another scene loaded): nothing to undo or redo. */
  reset(state) {
    this.past = [];
    this.future = [];
    this.current = state;
    this.lastKey = null;
    this.lastAt = -Infinity;
  }
  /** The state after an edit; returns whether it made a step (false if nothing changed). */
  record(state, { key = null, now = Date.now() } = {}) {
    if (state === this.current) return false;
    const merge = key !== null && key === this.lastKey && now - this.lastAt < this.coalesceMs && this.past.length > 0;
    if (!merge) {
      this.past.push(this.current);
      if (this.past.length > this.limit) this.past.shift();
    }
    this.current = state;
    this.future = [];
    this.lastKey = key;
    this.lastAt = now;
    return true;
  }
  canUndo() { return this.past.length > 0; }
  canRedo() { return this.future.length > 0; }
  /** The state to go back to, or null. */
  undo() { return this.step(this.past, this.future); }
  /** The state undone last, or null. */
  redo() { return this.step(this.future, this.past); }
  step(from, to) {
    if (from.length === 0) return null;
    to.push(this.current);
    this.current = from.pop();
    this.lastKey = null;
    return this.current;
  }
}
