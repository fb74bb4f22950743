// The scene's render scale while it animates (playback, drive mode). Without a GPU,
// software WebGL spends a frame mostly on presenting the canvas and filling its pixels;
// where frames of the scene are dropped, the scene is drawn at `min` of the full
// resolution per axis (the canvas keeps its size on the page) rather than at fewer
// frames, until the animation stops: a paused or scrubbed picture is always drawn at full
// resolution. One change each way: resizing the drawing buffer costs frames itself.

const WINDOW = 30; // frames judged together
const DROPS = 3;   // frames taking over 1.5 display intervals in a window that lower the scale

export class RenderScale {
  constructor({ min = 0.5 } = {}) {
    this.min = min;
    this.period = Infinity; // the display's frame interval [ms]: the shortest seen
    this.restart();
  }

  /** Forgets the frames seen (the animation stopped); the scale returns to 1. */
  restart() {
    this.value = 1;
    this.frames = 0;
    this.drops = 0;
  }

  /** One animated frame `dtMs` after the previous one; returns the scale to draw at. */
  frame(dtMs) {
    if (!(dtMs > 0) || this.value === this.min) return this.value;
    this.period = Math.min(this.period, Math.max(4, dtMs));
    if (dtMs > 1.5 * this.period) this.drops += 1;
    if (++this.frames < WINDOW) return this.value;
    if (this.drops >= DROPS) this.value = this.min;
    this.frames = 0;
    this.drops = 0;
    return this.value;
  }
}
