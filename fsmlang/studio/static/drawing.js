// The LTS drawing: fsmlang's DOT text laid out by Graphviz (WebAssembly, vendored), shown as SVG
// with pan (drag) and zoom (wheel, buttons), and states marked by their DOT ids (s0, s1, ..., err).

import { Graphviz } from "./vendor/graphviz/graphviz.js";

let graphviz = null;
async function engine() {
  if (!graphviz) graphviz = await Graphviz.load();
  return graphviz;
}

export class Drawing {
  constructor(frame, host) {
    this.frame = frame;
    this.host = host;
    this.scale = 1; this.x = 0; this.y = 0;
    this.minScale = 0; this.focusState = null; // a large neighbourhood: its readable size, its centre
    this.ids = null; // drawn id -> original state (a neighbourhood view renumbers)
    this.nodes = new Map();
    frame.addEventListener("wheel", (e) => {
      e.preventDefault();
      const r = frame.getBoundingClientRect();
      this.zoomAt(e.deltaY < 0 ? 1.15 : 1 / 1.15, e.clientX - r.left, e.clientY - r.top);
    }, { passive: false });
    frame.addEventListener("pointerdown", (e) => {
      if (e.button !== 0) return;
      const sx = e.clientX - this.x, sy = e.clientY - this.y;
      frame.classList.add("panning");
      frame.setPointerCapture(e.pointerId);
      const move = (ev) => { this.x = ev.clientX - sx; this.y = ev.clientY - sy; this.apply(); };
      const up = () => {
        frame.classList.remove("panning");
        frame.removeEventListener("pointermove", move);
        frame.removeEventListener("pointerup", up);
      };
      frame.addEventListener("pointermove", move);
      frame.addEventListener("pointerup", up);
    });
  }

  apply() {
    this.host.style.transform = `translate(${this.x}px, ${this.y}px) scale(${this.scale})`;
  }

  zoomAt(f, cx, cy) {
    const s = Math.min(8, Math.max(0.05, this.scale * f));
    const k = s / this.scale;
    this.x = cx - (cx - this.x) * k;
    this.y = cy - (cy - this.y) * k;
    this.scale = s;
    this.apply();
  }

  zoom(f) {
    this.zoomAt(f, this.frame.clientWidth / 2, this.frame.clientHeight / 2);
  }

  // Fit the drawing to the pane, but no smaller than `minScale` (the last show's unless given: the
  // fit button passes 0); a drawing kept larger than the pane stays centred on its state in focus.
  fit(minScale = this.minScale) {
    const svg = this.host.querySelector("svg");
    if (!svg) return;
    const w = svg.width.baseVal.value || 1, h = svg.height.baseVal.value || 1;
    const fw = this.frame.clientWidth, fh = this.frame.clientHeight;
    const fitted = Math.min(1.6, (fw - 20) / w, (fh - 20) / h);
    this.scale = Math.max(minScale, fitted);
    this.x = (fw - w * this.scale) / 2;
    this.y = Math.max(6, (fh - h * this.scale) / 2);
    this.apply();
    if (this.scale > fitted && this.focusState !== null) this.centreOn(this.focusState);
  }

  message(text) {
    this.host.innerHTML = `<div class="msg"></div>`;
    this.host.firstChild.textContent = text;
    this.nodes = new Map();
    this.scale = 1; this.x = 0; this.y = 0;
    this.minScale = 0; this.focusState = null;
    this.apply();
  }

  setStale(stale) { this.frame.classList.toggle("stale", stale); }

  // `ids`: the original number of each drawn state (null: as drawn); `markable` false for a view
  // whose states are not the LTS's (the minimised one), which then marks nothing.
  async show(dot, ids = null, markable = true, { minScale = 0 } = {}) {
    const gv = await engine();
    this.host.innerHTML = gv.dot(dot);
    this.ids = ids;
    this.nodes = new Map();
    for (const g of markable ? this.host.querySelectorAll("g.node") : []) {
      const id = g.querySelector("title")?.textContent || "";
      let state = id === "err" ? -1 : /^s\d+$/.test(id) ? Number(id.slice(1)) : null;
      if (state !== null && ids && state >= 0) {
        const drawn = state;
        state = ids[drawn];
        const label = g.querySelector("text");
        if (label && label.textContent.startsWith(drawn + ":")) {
          label.textContent = state + label.textContent.slice(String(drawn).length);
        } else if (label && label.textContent === String(drawn)) label.textContent = String(state);
      }
      if (state !== null) { g.dataset.state = String(state); this.nodes.set(state, g); }
    }
    this.setStale(false);
    this.minScale = minScale;
    this.focusState = null;
    this.fit(minScale);
  }

  // Pan so that state `state` is in the middle of the pane (at the current scale).
  centreOn(state) {
    const g = this.nodes.get(state);
    if (!g) return;
    this.focusState = state;
    const f = this.frame.getBoundingClientRect(), b = g.getBoundingClientRect();
    this.x += f.left + f.width / 2 - (b.left + b.width / 2);
    this.y += f.top + f.height / 2 - (b.top + b.height / 2);
    this.apply();
  }

  // Mark states: `path` lightly, `current` strongly, `dead` as a deadlock; null clears.
  mark({ path = [], current = null, dead = null } = {}) {
    for (const g of this.nodes.values()) g.classList.remove("st-path", "st-current", "st-deadlock");
    for (const s of path) this.nodes.get(s)?.classList.add("st-path");
    if (current !== null) this.nodes.get(current)?.classList.add("st-current");
    if (dead !== null) this.nodes.get(dead)?.classList.add("st-deadlock");
  }

  has(state) { return this.nodes.has(state); }
}
