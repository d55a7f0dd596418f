// The simulator view: a run of foraging, soccer or formation streamed from the server (the editor's
// spec as the robots' controller) onto a canvas, with play/pause/seek over the frames received so
// far and the task's metrics plotted live (uPlot, vendored).

const uPlot = window.uPlot; // vendor/uplot/uPlot.iife.min.js, loaded by index.html before this module

const $ = (id) => document.getElementById(id);
const PLOT_COLOURS = ["#1565c0", "#c62828", "#2e7d32", "#f9a825", "#6a1b9a", "#00838f"];

// A metric named after an object colour is drawn in it (delivered_red red), one named after a team
// in the team's colour (goals_east orange), the others in turn.
function seriesColour(key, i, pal) {
  const words = key.split("_");
  const hue = Object.keys(pal.objects).find((c) => words.includes(c));
  const team = ["west", "east"].findIndex((t) => words.includes(t));
  return hue ? pal.objects[hue] : team >= 0 ? pal.teams[team] : PLOT_COLOURS[i % PLOT_COLOURS.length];
}

export class Simulator {
  constructor({ send, handlers, text, status }) {
    this.send = send; this.text = text; this.status = status;
    this.frames = []; this.scene = null; this.index = 0; this.playing = true; this.running = false;
    this.canvas = $("sim-canvas");
    this.ctx = this.canvas.getContext("2d");
    handlers.sim_event = (m) => this.event(m.event);
    handlers.sim = (m) => this.finished(m);
    $("sim-start").onclick = () => this.start();
    $("sim-stop").onclick = () => this.stop();
    $("sim-play").onclick = () => this.toggle();
    $("sim-seek").addEventListener("input", (e) => { this.playing = false; this.updatePlay(); this.show(Number(e.target.value)); });
    $("sim-task").addEventListener("change", (e) => { $("sim-robots").disabled = e.target.value === "soccer"; });
    // display options (sensing range, IDs): redraw the frame shown
    $("sim-show").addEventListener("change", () => { if (this.frames.length) this.show(this.index); });
    setInterval(() => this.tick(), 50);
    window.studioSim = this; // for the end-to-end tests
  }

  start() {
    this.frames = []; this.scene = null; this.index = 0; this.playing = true; this.running = true;
    this.plot?.destroy(); this.plot = null; this.keys = null;
    $("sim-note").textContent = "starting…";
    $("sim-stop").disabled = false;
    this.updatePlay();
    this.send("simulate", {
      task: $("sim-task").value, robots: $("sim-robots").value, steps: $("sim-steps").value,
      seed: $("sim-seed").value, use_spec: $("sim-use-spec").checked, text: this.text(),
    });
  }

  stop() {
    this.send("stop", { what: "sim" });
    this.running = false;
    $("sim-note").textContent = `stopped after ${this.frames.length} frames`;
  }

  toggle() {
    this.playing = !this.playing;
    if (this.playing && this.index >= this.frames.length - 1 && !this.running) this.index = 0;
    this.updatePlay();
  }

  updatePlay() { $("sim-play").textContent = this.playing ? "Pause" : "Play"; }

  event(e) {
    if (e.kind === "scene") {
      this.scene = e.scene;
      this.colours = e.scene.colours.states; // fsmlang.sim.palette's, as the CLI's renders
      $("sim-legend").innerHTML = Object.entries(this.colours).map(([s, c]) => `<span><i style="background:${c}"></i>${s}</span>`).join("");
      $("sim-note").textContent = `${e.scene.task}: running ${e.steps} steps`;
      this.fitCanvas();
      return;
    }
    this.frames.push(e.frame);
    $("sim-seek").max = String(this.frames.length - 1);
    if (e.frame.metrics) this.addMetrics();
  }

  finished(m) {
    this.running = false;
    $("sim-stop").disabled = true;
    if (m.status === "done") {
      const met = m.result.metrics;
      const parts = [];
      if (met.delivered) parts.push("delivered " + Object.entries(met.delivered).map(([c, k]) => `${c}: ${k}`).join(", "));
      if (met.goals) parts.push(`goals west ${met.goals.west} : ${met.goals.east} east`);
      $("sim-note").textContent = `finished: ${met.steps} steps` + (parts.length ? "; " + parts.join("; ") : "");
    } else {
      $("sim-note").textContent = m.result.message;
      this.status("the simulation stopped: " + m.result.message.split("\n")[0]);
    }
  }

  addMetrics() {
    const withMetrics = this.frames.filter((f) => f.metrics);
    if (!this.keys) this.keys = Object.keys(withMetrics[0].metrics);
    const data = [withMetrics.map((f) => f.t), ...this.keys.map((k) => withMetrics.map((f) => f.metrics[k] ?? null))];
    if (!this.plot) {
      this.plot = new uPlot({
        width: Math.min(620, $("sim-plot").clientWidth || 620), height: 150, legend: { show: true },
        scales: { x: { time: false } }, axes: [{ label: "time [s]" }, {}],
        series: [{ label: "t" }, ...this.keys.map((k, i) => ({ label: k, stroke: seriesColour(k, i, this.scene.colours), width: 1.5 }))],
      }, data, $("sim-plot"));
    } else if (withMetrics.length % 4 === 0 || !this.running) this.plot.setData(data);
  }

  tick() {
    if (!this.playing || !this.frames.length) return;
    // real time is 2 frames a tick (a frame is 5 steps of 0.1 s); a run streamed faster than it is
    // shown is caught up with, so that "playing" stays near the live end
    const lag = this.frames.length - 1 - this.index;
    if (lag > 0) this.show(this.index + Math.max(1, Math.ceil(lag / 25)));
    else if (this.index !== this.shown) this.show(this.index);
  }

  fitCanvas() {
    const [x0, y0, x1, y1] = this.scene.bounds;
    const w = this.canvas.width;
    this.canvas.height = Math.round(Math.min(400, w * (y1 - y0) / (x1 - x0)));
  }

  show(i) {
    this.index = Math.max(0, Math.min(i, this.frames.length - 1));
    this.shown = this.index;
    $("sim-seek").value = String(this.index);
    const f = this.frames[this.index];
    $("sim-time").textContent = `t = ${f.t.toFixed(1)} s (step ${f.step})` +
      (f.delivered ? " delivered " + Object.entries(f.delivered).map(([c, k]) => `${c}:${k}`).join(" ") : "") +
      (f.goals ? ` goals ${f.goals[0]} : ${f.goals[1]}` : "");
    this.draw(f);
  }

  draw(f) {
    const s = this.scene, c = this.ctx, W = this.canvas.width, H = this.canvas.height;
    const pal = s.colours; // every colour from the scene: the palette the CLI's pictures use
    const [x0, y0, x1, y1] = s.bounds;
    const k = Math.min((W - 8) / (x1 - x0), (H - 8) / (y1 - y0));
    const X = (x) => 4 + (x - x0) * k, Y = (y) => H - 4 - (y - y0) * k;
    const disc = (x, y, r, fill, stroke) => {
      c.beginPath(); c.arc(X(x), Y(y), r, 0, 2 * Math.PI); c.fillStyle = fill; c.fill();
      if (stroke) { c.strokeStyle = stroke; c.lineWidth = 1; c.stroke(); }
    };
    c.clearRect(0, 0, W, H);
    c.strokeStyle = "black"; c.lineWidth = 2;
    c.strokeRect(X(x0), Y(y1), (x1 - x0) * k, (y1 - y0) * k);
    for (const [x, y, r] of s.obstacles) disc(x, y, r * k, pal.obstacle);
    for (const [col, [bx, by]] of Object.entries(s.bins || {})) {
      c.strokeStyle = pal.objects[col] || pal.off; c.lineWidth = 2;
      c.beginPath(); c.arc(X(bx), Y(by), 0.6 * k, 0, 2 * Math.PI); c.stroke();
    }
    for (const [col, objs] of Object.entries(f.objects || {})) {
      for (const [x, y, st] of objs) {
        if (st === 2) continue; // delivered
        const size = st === 1 ? 7 : 5;
        c.fillStyle = pal.objects[col] || pal.off;
        c.fillRect(X(x) - size / 2, Y(y) - size / 2, size, size);
        if (st === 1) { c.strokeStyle = "black"; c.lineWidth = 1; c.strokeRect(X(x) - size / 2, Y(y) - size / 2, size, size); }
      }
    }
    if (f.slots) {
      c.strokeStyle = "black"; c.lineWidth = 1;
      for (const [x, y] of f.slots) {
        c.beginPath(); c.moveTo(X(x) - 3, Y(y) - 3); c.lineTo(X(x) + 3, Y(y) + 3);
        c.moveTo(X(x) + 3, Y(y) - 3); c.lineTo(X(x) - 3, Y(y) + 3); c.stroke();
      }
    }
    if (f.ball) { // each goal in the colour of the team that defends it (west's at x0)
      [x0, x1].forEach((x, t) => { c.fillStyle = pal.teams[t]; c.fillRect(X(x) - 3, Y(0.25), 6, 0.5 * k); });
    }
    const r = Math.max(3, s.radius * k);
    const show = new Set([...document.querySelectorAll("#sim-show input:checked")].map((e) => e.value));
    this.drawn = { range: 0, ids: [] }; // what the last frame drew of them (the tests read it)
    // (the studio's runs see all around, fov 360: a field of view is `simulate --show fov`'s)
    if (show.has("range") && s.sensing_range != null) {
      c.setLineDash([4, 3]); c.lineWidth = 1;
      f.pos.forEach(([x, y], i) => {
        c.strokeStyle = this.colours[f.states[i]] || pal.off;
        c.beginPath(); c.arc(X(x), Y(y), s.sensing_range * k, 0, 2 * Math.PI); c.stroke();
        this.drawn.range++;
      });
      c.setLineDash([]);
    }
    f.pos.forEach(([x, y], i) => {
      const state = this.colours[f.states[i]] || pal.off;
      if (s.team) { disc(x, y, r, pal.teams[s.team[i]], "black"); disc(x, y, 0.55 * r, state, "white"); }
      else disc(x, y, r, state, "black");
    });
    if (f.ball) disc(f.ball[0], f.ball[1], Math.max(3, 0.02 * k), pal.ball, "black");
    if (show.has("ids")) {
      c.fillStyle = "black"; c.font = "10px sans-serif";
      f.pos.forEach(([x, y], i) => { c.fillText(String(i), X(x) + r + 1, Y(y) - r - 1); this.drawn.ids.push(i); });
    }
  }
}
