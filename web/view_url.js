// The view in the URL, so that it can be shared: the motion or result shown,
// the frame, the panels' inputs and the view's toggles, as query parameters
// (`?key=K&frame=F&q=...`). The page rewrites the URL with
// history.replaceState as the view changes (no history entry per frame) and
// restores the view from it at load.

// Parameter -> the id of the input it mirrors.
export const INPUTS = { q: "query-input", sq: "select-query", mode: "select-mode",
                        mq: "match-query", k: "match-k", g: "match-group" };

// Writes at most once per `kInterval` ms: playing changes the frame 120 times
// a second, and browsers throttle replaceState.
const kInterval = 300;

export class ViewUrl {
  constructor() {
    this.params = new URLSearchParams(location.search);
    this.pending = null;
    this.timer = null;
  }

  get(name) {
    return this.params.get(name);
  }

  // Replaces the parameters named in `values` (null or "" removes one).
  set(values) {
    for (const [name, value] of Object.entries(values)) {
      if (value === null || value === undefined || value === "") this.params.delete(name);
      else this.params.set(name, String(value));
    }
    if (!this.timer) this.timer = setTimeout(() => this.flush(), kInterval);
  }

  flush() {
    clearTimeout(this.timer);
    this.timer = null;
    const text = this.params.toString();
    history.replaceState(null, "", text ? `?${text}` : location.pathname);
  }
}
