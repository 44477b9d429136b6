// The sidebar's lists: the stored motions (filtered by the search box) and
// the synthesized results, the one shown highlighted; a click opens one.

export function showMotions(list, motions, filter, currentKey, onOpen) {
  const wanted = filter.toLowerCase();
  list.replaceChildren();
  for (const motion of motions) {
    if (wanted && !motion.key.toLowerCase().includes(wanted)) continue;
    const li = document.createElement("li");
    li.textContent = motion.key;
    li.title = `${motion.frame_count} frames, ${motion.joint_count} joints, ` +
               `${(1 / motion.frame_time).toFixed(1)} fps, ${motion.layout}`;
    li.dataset.key = motion.key;
    if (motion.key === currentKey) li.classList.add("current");
    li.addEventListener("click", () => onOpen(motion.key));
    list.append(li);
  }
}

export function showResultList(list, results, currentName, onOpen) {
  list.replaceChildren();
  for (const result of results) {
    const li = document.createElement("li");
    li.textContent = result.name;
    li.title = `${result.frame_count} frames, ${result.segments.length} segments ` +
               `(${result.mode} mode), ${result.transitions.length} transitions`;
    li.dataset.result = result.name;
    if (result.name === currentName) li.classList.add("current");
    li.addEventListener("click", () => onOpen(result.name));
    list.append(li);
  }
}
