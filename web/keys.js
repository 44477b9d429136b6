// The keys of Blender's timeline and of video players: Space plays or pauses,
// Left/Right (and `,`/`.`) step one frame, Shift+Left/Right jump to the
// previous/next mark (a phase boundary, a query hit, a transition), Home/End
// go to the first/last frame, `[`/`]` step the speed down/up, `f` turns the
// camera's following on or off. Keys typed into
// a text field are the field's.

const TYPING = new Set(["INPUT", "SELECT", "TEXTAREA"]);
const NOT_TYPED = new Set(["range", "checkbox", "button", "submit"]);

// actions: {toggle(), step(frames), mark(direction), home(), end(), speed(direction), follow()}.
export function bindKeys(target, actions) {
  target.addEventListener("keydown", (event) => {
    if (event.ctrlKey || event.metaKey || event.altKey) return;
    const element = event.target;
    if (element && TYPING.has(element.tagName) && !NOT_TYPED.has(element.type)) return;
    const handled = dispatch(event, actions);
    if (handled) event.preventDefault();
  });
  // A focused button or check box would also take Space as a click (on key up).
  target.addEventListener("keyup", (event) => {
    const element = event.target;
    const clickable = element && (element.tagName === "BUTTON" || element.type === "checkbox");
    if (event.key === " " && clickable) event.preventDefault();
  });
  // A menu keeps the arrows while focused: once a value is picked, the keys are the player's again.
  target.addEventListener("change", (event) => {
    if (event.target && event.target.tagName === "SELECT") event.target.blur();
  });
}

function dispatch(event, actions) {
  switch (event.key) {
    case " ":
      actions.toggle();
      return true;
    case "ArrowLeft":
      if (event.shiftKey) actions.mark(-1); else actions.step(-1);
      return true;
    case "ArrowRight":
      if (event.shiftKey) actions.mark(1); else actions.step(1);
      return true;
    case ",":
      actions.step(-1);
      return true;
    case ".":
      actions.step(1);
      return true;
    case "Home":
      actions.home();
      return true;
    case "End":
      actions.end();
      return true;
    case "[":
      actions.speed(-1);
      return true;
    case "]":
      actions.speed(1);
      return true;
    case "f":
      actions.follow();
      return true;
    default:
      return false;
  }
}

// The nearest mark strictly before (direction -1) or after (+1) `frame`, or
// `frame` itself when there is none that way.
export function nextMark(marks, frame, direction) {
  let best = frame;
  for (const mark of marks) {
    if (direction > 0 ? mark > frame && (best === frame || mark < best)
                      : mark < frame && (best === frame || mark > best)) {
      best = mark;
    }
  }
  return best;
}

// The frames Shift+Left/Right jump between: the phase boundaries of `motion`
// (the page's state.motion), the starts and ends of `hits` (query.js) and a
// result's transitions.
export function marksOf(motion, hits, result) {
  const frameOf = (ms) => Math.round(ms / 1000 / motion.frame_time);
  const frames = [];
  for (const channel of motion.phases.channels) {
    for (const s of channel.segments) frames.push(frameOf(s.start_ms), frameOf(s.end_ms));
  }
  for (const hit of hits) {
    if (hit.start_frame !== null) frames.push(hit.start_frame, hit.end_frame);
  }
  if (result) frames.push(...result.transitions);
  return frames;
}

// The speed one step from `current` among `speeds` (ascending), kept at the ends.
export function nextSpeed(speeds, current, direction) {
  const at = speeds.indexOf(current);
  return speeds[Math.max(0, Math.min(speeds.length - 1, at + direction))];
}
