// The page's state in one place, with one change counter: every mutation goes through `set` (or
// `touch` after an in-place change) and bumps `version`; views rebuild what they cache when the
// version (or the plan in force) differs from what they drew, instead of keeping memo keys of their own.

export class Store {
  constructor(initial) {
    this.state = initial;
    this.version = 0;
  }

  /** Merge `patch` into the state and count a change. */
  set(patch) {
    Object.assign(this.state, patch);
    this.version += 1;
  }

  /** Count a change made in place (a Set or Map of the state edited directly). */
  touch() {
    this.version += 1;
  }
}
