// The matches panel: the frames of the database whose pose features best
// continue the current frame of the shown motion (/api/match), kept up to date
// as the playhead moves, and a click on one asks the page to show that motion
// at that frame. A frame the index cannot match (incomplete, or a database
// without features) shows the server's message instead.
import { getJson } from "./api.js";
import { costBars } from "./match_debugger.js";

// At most one request in flight and one every `kInterval` ms: a playing motion
// changes frame 120 times a second, the list need not. Only frames whose
// features are complete are asked for (/api/features): the last second or so
// of a motion cannot be matched, and asking would be a 400 each time.
// Matches are asked grouped (`group`, the panel's "runs" input): a frame within
// that many frames of a better match of the same motion is not listed, so
// that a run of neighbouring frames counts once.
const kInterval = 250;

export class MatchPanel {
  // onJump(key, frame, match) is called when a match is clicked, onCompare(match)
  // when its compare button is.
  constructor(form, status, list, onJump, onCompare) {
    this.query = form.querySelector("#match-query");
    this.k = form.querySelector("#match-k");
    this.group = form.querySelector("#match-group");
    this.status = status;
    this.list = list;
    this.onJump = onJump;
    this.onCompare = onCompare;
    this.matches = [];
    this.wanted = null;   // {key, frame} the list should show
    this.matchable = new Map();  // key -> {first, end} of complete frames, or {reason}
    this.shown = null;    // the {key, frame, query, k} it shows (or is fetching)
    this.busy = false;
    this.last = 0;
    form.addEventListener("submit", (event) => {
      event.preventDefault();
      this.shown = null;  // the options changed: ask again
      this.pump();
    });
  }

  // The page calls this whenever the shown frame changes.
  follow(key, frame) {
    this.wanted = { key, frame };
    if (!this.matchable.has(key)) {
      this.matchable.set(key, null);  // asking
      getJson("/api/features", { key }).then((result) => {
        const f = result.features;
        this.matchable.set(key, f ? { first: f.first_complete, end: f.first_complete + f.complete_count }
                                  : { reason: result.reason });
        this.pump();
      }, (error) => this.matchable.set(key, { reason: error.message }));
    }
    this.pump();
  }

  // Why the frame wanted cannot be matched, or "" when it can.
  unmatchable(want) {
    const range = this.matchable.get(want.key);
    if (range.reason) return `${want.key}: ${range.reason}`;
    if (want.frame >= range.first && want.frame < range.end) return "";
    return `${want.key}@${want.frame}: not matchable (its features reach past the motion); ` +
           `frames ${range.first}:${range.end} are`;
  }

  pump() {
    if (!this.wanted || this.busy || !this.matchable.get(this.wanted.key)) return;
    const want = { ...this.wanted, query: this.query.value.trim(), k: this.k.value,
                   group: this.group.value };
    const same = this.shown && Object.keys(want).every((name) => want[name] === this.shown[name]);
    if (same) return;
    const why = this.unmatchable(want);
    if (why) {
      this.shown = want;
      this.matches = [];
      this.list.replaceChildren();
      this.status.classList.remove("error");
      this.status.textContent = why;
      this.onMatches(want, []);
      return;
    }
    const wait = this.last + kInterval - performance.now();
    if (wait > 0) {
      if (!this.timer) this.timer = setTimeout(() => { this.timer = null; this.pump(); }, wait);
      return;
    }
    this.fetch(want);
  }

  async fetch(want) {
    this.busy = true;
    this.shown = want;
    this.last = performance.now();
    const params = { after: `${want.key}@${want.frame}`, k: want.k, group: want.group };
    if (want.query) params.query = want.query;
    try {
      const result = await getJson("/api/match", params);
      this.matches = result.matches;
      this.status.classList.remove("error");
      this.status.textContent =
          `${want.key}@${want.frame}: ${result.matches.length} match` +
          `${result.matches.length === 1 ? "" : "es"} of ${result.candidate_frames} frames in ` +
          `${result.time_us.search.toFixed(0)} us${result.budget_exhausted ? " (budget cut)" : ""}`;
      this.list.replaceChildren(...result.matches.map((match) => this.item(match)));
      this.onMatches(want, result.matches);
    } catch (error) {
      this.matches = [];
      this.onMatches(want, []);
      this.list.replaceChildren();
      this.status.classList.add("error");
      this.status.textContent = error.message;
    }
    this.busy = false;
    this.pump();
  }

  item(match) {
    const li = document.createElement("li");
    const segment = match.segment
        ? `  hit ${match.segment.index} frames ${match.segment.start_frame}:${match.segment.end_frame}` : "";
    li.textContent = `${match.key}@${match.frame}  cost ${match.cost.toPrecision(4)}${segment}`;
    li.dataset.key = match.key;
    li.dataset.frame = match.frame;
    li.addEventListener("click", () => this.onJump(match.key, match.frame, match));
    const button = document.createElement("button");
    button.className = "compare";
    button.textContent = "compare";
    button.title = "show this match beside the current motion, in step";
    button.addEventListener("click", (event) => {
      event.stopPropagation();
      this.onCompare(match);
    });
    li.append(" ", button);
    const bars = costBars(match);
    if (bars) li.append(" ", bars);
    return li;
  }

  onMatches() {}  // replaced by the page: (want {key, frame}, matches) after each answer
}
