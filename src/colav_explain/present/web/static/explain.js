// Explanation requests, in one module: one request in flight, answers cached by request body,
// the newest wanted answer shown; a stale answer is kept in the cache but never shown.

export class Explainer {
  constructor(fetcher, onChange) {
    this.fetcher = fetcher;
    this.onChange = onChange;
    this.cache = new Map();
    this.wanted = null;
    this.shown = null;
    this.current = null;
    this.error = null;
    this.inflight = false;
  }

  /** True when the answer to the last wanted request is shown (or failed). */
  get ready() {
    return this.wanted !== null && this.wanted === this.shown;
  }

  /** Ask for the explanation of `body` (no request when cached or already wanted). */
  want(body) {
    const key = JSON.stringify(body);
    if (key === this.wanted) return;
    this.wanted = key;
    this.error = null;
    if (this.cache.has(key)) {
      this.current = this.cache.get(key);
      this.shown = key; // the caller renders: no onChange from inside its own frame
    } else {
      this._pump();
    }
  }

  /** Keep an answer obtained another way (a question) under the body it answers. */
  remember(body, explanation) {
    this.cache.set(JSON.stringify(body), explanation);
  }

  /** Forget what is wanted (the next `want` asks again, from the cache when it can). */
  reset() {
    this.wanted = null;
  }

  clear() {
    this.cache.clear();
    this.reset();
  }

  async _pump() {
    const key = this.wanted;
    if (this.inflight || key === null || this.cache.has(key)) return;
    this.inflight = true;
    try {
      const explanation = await this.fetcher(JSON.parse(key));
      this.cache.set(key, explanation);
      if (key === this.wanted) Object.assign(this, { current: explanation, shown: key });
    } catch (err) {
      if (key === this.wanted) Object.assign(this, { current: null, shown: key, error: err.message });
    } finally {
      this.inflight = false;
      if (this.wanted !== key) this._pump();
      else if (this.wanted !== null && this.cache.has(this.wanted)) {
        this.current = this.cache.get(this.wanted);
        this.shown = this.wanted;
      }
      this.onChange();
    }
  }
}
