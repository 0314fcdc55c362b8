// One shared playback clock driven by requestAnimationFrame over the precomputed run.
// Every view reads its time; nothing is fetched per frame.

export const RATES = [0.5, 1, 2, 4, 8, 16];

export class PlaybackClock {
  constructor(onTick) {
    this.onTick = onTick;
    this.duration = 0;
    this.time = 0;
    this.rate = 1;
    this.playing = false;
    this._last = null;
    this._frame = this._frame.bind(this);
  }

  reset(duration, time = 0) {
    this.duration = duration;
    this.pause();
    this.seek(time);
  }

  play() {
    if (this.playing) return;
    if (this.time >= this.duration) this.time = 0;
    this.playing = true;
    this._last = null;
    requestAnimationFrame(this._frame);
    this.onTick(this);
  }

  pause() {
    this.playing = false;
    this.onTick(this);
  }

  toggle() {
    if (this.playing) this.pause();
    else this.play();
  }

  seek(t) {
    this.time = Math.min(Math.max(Number(t) || 0, 0), this.duration);
    this.onTick(this);
  }

  step(dt) {
    this.pause();
    this.seek(this.time + dt);
  }

  setRate(rate) {
    this.rate = RATES.includes(rate) ? rate : 1;
    this.onTick(this);
  }

  faster(direction) {
    const i = RATES.indexOf(this.rate) + direction;
    this.setRate(RATES[Math.min(Math.max(i, 0), RATES.length - 1)]);
  }

  _frame(now) {
    if (!this.playing) return;
    if (this._last !== null) {
      this.time = Math.min(this.time + ((now - this._last) / 1000) * this.rate, this.duration);
      if (this.time >= this.duration) this.playing = false;
      this.onTick(this);
    }
    this._last = now;
    if (this.playing) requestAnimationFrame(this._frame);
  }
}
