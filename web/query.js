// The query box: runs a PhaseQuery (/api/query), lists its hits, and on a
// click on a hit asks the page to jump there. A bad query shows the server's
// message, which points at the column.
import { getJson } from "./api.js";

export class QueryPanel {
  // onJump(key, startFrame, hit) is called when a hit is clicked.
  constructor(form, status, list, onJump) {
    this.input = form.querySelector("input");
    this.status = status;
    this.list = list;
    this.onJump = onJump;
    this.hits = [];
    form.addEventListener("submit", (event) => {
      event.preventDefault();
      this.run(this.input.value);
    });
  }

  async run(text) {
    this.list.replaceChildren();
    this.status.classList.remove("error");
    this.status.textContent = "querying...";
    try {
      const result = await getJson("/api/query", { query: text });
      this.hits = result.hits;
      this.status.textContent =
          `${result.count} hit${result.count === 1 ? "" : "s"}${result.truncated ? " (cut)" : ""}`;
      for (const hit of result.hits) this.list.append(this.item(hit));
    } catch (error) {
      this.hits = [];
      this.status.classList.add("error");
      this.status.textContent = error.message;
    }
    this.onHits(this.hits);
  }

  item(hit) {
    const li = document.createElement("li");
    const frames = hit.start_frame === null ? "no frames" : `frames ${hit.start_frame}:${hit.end_frame}`;
    const phases = hit.phases.map((p) => `${p.channel}=${p.value}`).join(" ");
    li.textContent = `${hit.key}  ${(hit.start_ms / 1000).toFixed(2)}-${(hit.end_ms / 1000).toFixed(2)} s  ${frames}  ${phases}`;
    li.addEventListener("click", () => this.onJump(hit.key, hit.start_frame ?? 0, hit));
    return li;
  }

  // The hits of one motion, for the timeline.
  hitsOf(key) {
    return this.hits.filter((hit) => hit.key === key);
  }

  onHits() {}  // replaced by the page
}
