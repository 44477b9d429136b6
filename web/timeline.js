// The phase timeline, drawn as ELAN draws tiers: one lane per channel, each
// phase a colored segment labelled with its value, a playhead, and the current
// query's hits marked in a lane of their own. A click anywhere seeks there.

const PALETTE = ["#4e79a7", "#f28e2b", "#59a14f", "#e15759", "#76b7b2", "#edc948",
                 "#b07aa1", "#ff9da7", "#9c755f", "#bab0ac"];

function colorOf(value, colors) {
  if (!colors.has(value)) colors.set(value, PALETTE[colors.size % PALETTE.length]);
  return colors.get(value);
}

export class Timeline {
  // onSeek(seconds) is called on a click.
  constructor(container, onSeek) {
    this.container = container;
    this.onSeek = onSeek;
    this.duration = 1;
    this.lanes = document.createElement("div");
    this.lanes.className = "lanes";
    this.playhead = document.createElement("div");
    this.playhead.className = "playhead";
    container.append(this.lanes, this.playhead);
    container.addEventListener("click", (event) => {
      const area = this.lanes.getBoundingClientRect();
      const labelWidth = this.labelWidth();
      const x = event.clientX - area.left - labelWidth;
      if (x < 0) return;
      this.onSeek((x / (area.width - labelWidth)) * this.duration);
    });
  }

  labelWidth() {
    const label = this.lanes.querySelector(".lane-label");
    return label ? label.getBoundingClientRect().width : 0;
  }

  percent(ms) {
    return `${Math.max(0, Math.min(100, (ms / 1000 / this.duration) * 100))}%`;
  }

  addLane(name, className) {
    const lane = document.createElement("div");
    lane.className = `lane ${className}`;
    const label = document.createElement("div");
    label.className = "lane-label";
    label.textContent = name;
    label.title = name;
    const track = document.createElement("div");
    track.className = "lane-track";
    lane.append(label, track);
    this.lanes.append(lane);
    return track;
  }

  addSegment(track, startMs, endMs, text, color) {
    const segment = document.createElement("div");
    segment.className = "segment";
    segment.style.left = this.percent(startMs);
    segment.style.width = `calc(${this.percent(endMs - startMs)} - 1px)`;
    segment.style.background = color;
    segment.textContent = text;
    segment.title = `${text}  ${(startMs / 1000).toFixed(2)}-${(endMs / 1000).toFixed(2)} s`;
    track.append(segment);
    return segment;
  }

  // `phases` is /api/phases; `durationSeconds` the motion's length.
  show(phases, durationSeconds) {
    this.duration = Math.max(durationSeconds, 1e-3);
    this.lanes.replaceChildren();
    this.colors = new Map();
    for (const channel of phases.channels) {
      const track = this.addLane(channel.name, "phase-lane");
      for (const s of channel.segments) {
        this.addSegment(track, s.start_ms, s.end_ms, s.value, colorOf(s.value, this.colors));
      }
    }
    if (phases.channels.length === 0) this.addLane("(no phases)", "empty-lane");
    this.hitTrack = this.addLane("query hits", "hit-lane");
  }

  // A synthesized result's sidecar (/api/results): a lane of its source
  // segments (KEY frames START:END, colored by source motion) and a lane of its
  // transition marks. onOpenSource(key, frame) is called on a double click.
  showSources(result, onOpenSource) {
    const msOf = (frame) => frame * result.frame_time * 1000;
    const sources = this.addLane("sources", "source-lane");
    for (const s of result.segments) {
      const label = `${s.key} frames ${s.source_start}:${s.source_end}`;
      const segment = this.addSegment(sources, msOf(s.output_start), msOf(s.output_end), label,
                                      colorOf(s.key, this.colors));
      segment.dataset.key = s.key;
      segment.dataset.sourceStart = s.source_start;
      segment.addEventListener("dblclick", (event) => {
        event.stopPropagation();
        onOpenSource(s.key, s.source_start);
      });
    }
    const marks = this.addLane("transitions", "transition-lane");
    for (const frame of result.transitions) {
      const mark = document.createElement("div");
      mark.className = "transition";
      mark.style.left = this.percent(msOf(frame));
      mark.dataset.frame = frame;
      mark.title = `transition at frame ${frame}`;
      marks.append(mark);
    }
  }

  // The compared motion's lane (compare.js `shown`, or null to remove it): the
  // span of the page's frames over which it has frames, labelled KEY@FIRST.
  showCompare(shown, frameTime) {
    this.lanes.querySelector(".compare-lane")?.remove();
    if (!shown) return;
    const first = Math.max(0, -shown.shift);
    const end = shown.frame_count - shown.shift;
    const track = this.addLane(`compare ${shown.key}`, "compare-lane");
    const segment = this.addSegment(track, first * frameTime * 1000, end * frameTime * 1000,
                                    `${shown.key}@${first + shown.shift}`, "#f28e2b");
    segment.dataset.key = shown.key;
  }

  // Marks the hits (query.js) that fall in this motion.
  markHits(hits) {
    if (!this.hitTrack) return;
    this.hitTrack.replaceChildren();
    for (const hit of hits) this.addSegment(this.hitTrack, hit.start_ms, hit.end_ms, "", "#ffffff");
  }

  setTime(seconds) {
    const labelWidth = this.labelWidth();
    const fraction = Math.max(0, Math.min(1, seconds / this.duration));
    this.playhead.style.left = `calc(${labelWidth}px + (100% - ${labelWidth}px) * ${fraction})`;
  }
}
