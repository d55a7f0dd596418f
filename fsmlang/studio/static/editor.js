// The FSP editor: a textarea over a highlighted <pre>. Tokens come from fsmlang's own tokenizer
// rules (keywords and operators served by /api/syntax, the same tables fsmlang fmt and the Pygments
// lexer use); diagnostics are drawn as squiggles with a hover message and hint.

function escapeHtml(s) {
  return s.replace(/[&<>]/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;" }[c]));
}

function escapeRe(s) {
  return s.replace(/[.*+?^${}()|[\]\\]/g, "\\$&");
}

// The same alternation as fsmlang.syntax.format._TOKEN_RE, in the same order (longest operators first).
export function makeTokenizer(syntax) {
  const ops = syntax.operators.map(escapeRe).join("|");
  const re = new RegExp(
    "(?<ws>[ \\t\\r\\n\\f\\v]+)|(?<comment>//[^\\n]*|/\\*[\\s\\S]*?\\*/)|(?<unclosed>/\\*[\\s\\S]*)" +
    "|(?<string>\"(?:[^\"\\\\\\n]|\\\\.)*\")|(?<number>\\d+)|(?<ident>[A-Za-z_][A-Za-z0-9_]*)" +
    "|(?<op>" + ops + ")|(?<error>[\\s\\S])", "g");
  const keywords = new Set(syntax.keywords);
  const constants = new Set(syntax.constants);
  return function tokenize(text) {
    const out = [];
    re.lastIndex = 0;
    let m;
    while ((m = re.exec(text)) !== null) {
      const g = m.groups;
      let kind = Object.keys(g).find((k) => g[k] !== undefined);
      const value = m[0];
      if (kind === "unclosed") kind = "error";
      else if (kind === "ident") {
        kind = keywords.has(value) ? (constants.has(value) ? "const" : "keyword")
          : /^[A-Z]/.test(value) ? "process" : "action";
      }
      out.push({ kind, start: m.index, end: m.index + value.length });
    }
    return out;
  };
}

// Offsets of the starts of lines, for (line, column) <-> offset (both 1-based as fsmlang's spans).
function lineStarts(text) {
  const starts = [0];
  for (let i = 0; i < text.length; i++) if (text[i] === "\n") starts.push(i + 1);
  return starts;
}

export class Editor {
  constructor(root, tokenize, onChange) {
    this.ta = root.querySelector("textarea");
    this.pre = root.querySelector("pre");
    this.gutter = root.querySelector(".gutter");
    this.tooltip = root.querySelector(".tooltip");
    this.root = root;
    this.tokenize = tokenize;
    this.onChange = onChange;
    this.marks = []; // {start, end, severity, message, hint}
    this.stepMark = null; // [{start, end}]
    this.ta.addEventListener("input", () => { this.render(); this.onChange(this.text); });
    this.ta.addEventListener("scroll", () => this.syncScroll());
    this.ta.addEventListener("keydown", (e) => this.keydown(e));
    this.ta.addEventListener("mousemove", (e) => this.hover(e));
    this.ta.addEventListener("mouseleave", () => { this.tooltip.hidden = true; });
  }

  get text() { return this.ta.value; }

  setText(text) {
    this.ta.value = text;
    this.marks = [];
    this.stepMark = null;
    this.render();
  }

  keydown(e) {
    if (e.key === "Tab" && !e.ctrlKey && !e.altKey) { // indent instead of leaving the editor
      e.preventDefault();
      const { selectionStart: s, selectionEnd: t } = this.ta;
      this.ta.setRangeText("    ", s, t, "end");
      this.ta.dispatchEvent(new Event("input"));
    }
  }

  offsetOf(line, column) {
    const starts = this.starts || lineStarts(this.text);
    if (line < 1) return 0;
    if (line > starts.length) return this.text.length;
    return Math.min(starts[line - 1] + Math.max(0, column - 1), this.text.length);
  }

  // A span [line, col, end_line, end_col] as offsets; an empty span covers the word it starts.
  range(line, column, endLine, endColumn) {
    const start = this.offsetOf(line, column);
    let end = endLine ? this.offsetOf(endLine, endColumn) : start;
    if (end <= start) {
      end = start;
      while (end < this.text.length && /[A-Za-z0-9_]/.test(this.text[end])) end++;
      if (end === start) end = Math.min(start + 1, this.text.length);
      if (end === start && start > 0) return { start: start - 1, end: start };
    }
    return { start, end };
  }

  setDiagnostics(list) {
    this.starts = lineStarts(this.text);
    this.marks = list.filter((d) => d.line > 0).map((d) => ({
      ...this.range(d.line, d.column, d.end_line, d.end_column),
      severity: d.severity, message: d.message, hint: d.hint || null,
    }));
    this.render();
  }

  // Highlight source places of a trace step; scroll the first into view.
  showPlaces(places) {
    this.starts = lineStarts(this.text);
    this.stepMark = places.map((p) => this.range(p[0], p[1], p[2], p[3]));
    this.render();
    if (this.stepMark.length) {
      const line = places[0][0];
      const lh = parseFloat(getComputedStyle(this.ta).lineHeight);
      const top = (line - 1) * lh;
      if (top < this.ta.scrollTop || top > this.ta.scrollTop + this.ta.clientHeight - 2 * lh) {
        this.ta.scrollTop = Math.max(0, top - this.ta.clientHeight / 3);
      }
    }
  }

  reveal(line, column) {
    this.starts = lineStarts(this.text);
    const off = this.offsetOf(line, column);
    this.ta.focus();
    this.ta.setSelectionRange(off, off);
    const lh = parseFloat(getComputedStyle(this.ta).lineHeight);
    this.ta.scrollTop = Math.max(0, (line - 1) * lh - this.ta.clientHeight / 3);
  }

  render() {
    const text = this.text;
    this.starts = lineStarts(text);
    const tokens = this.tokenize(text);
    // every boundary where a token, squiggle or step mark starts or ends
    const cuts = new Set([0, text.length]);
    for (const t of tokens) { cuts.add(t.start); cuts.add(t.end); }
    const decos = [...this.marks.map((m) => ({ ...m, cls: "sq-" + m.severity })),
      ...(this.stepMark || []).map((m) => ({ ...m, cls: "hl-step" }))];
    for (const d of decos) { cuts.add(d.start); cuts.add(d.end); }
    const points = [...cuts].sort((a, b) => a - b);
    // a squiggle over nothing visible (the end of a line, of the text) gets a blank to underline,
    // drawn before the line break: it sits past the line's last character and shifts nothing
    const eol = new Map();
    for (const d of decos) {
      if (d.cls.startsWith("sq-") && d.cls !== "sq-note" && /^[\r\n]*$/.test(text.slice(d.start, d.end))) {
        eol.set(d.start, d.severity);
        d.eol = true; // drawn as the blank only, not as an underlined line break too
      }
    }
    let html = "";
    let ti = 0;
    for (let i = 0; i + 1 < points.length || (i + 1 === points.length && eol.has(points[i])); i++) {
      const a = points[i], b = points[i + 1] ?? a;
      if (eol.has(a)) html += `<span class="sq-${eol.get(a)} sq-eol"> </span>`;
      if (b === a) break;
      while (ti < tokens.length && tokens[ti].end <= a) ti++;
      const kind = ti < tokens.length ? tokens[ti].kind : "ws";
      const classes = [];
      if (kind !== "ws") classes.push("t-" + kind);
      for (const d of decos) if (d.start <= a && b <= d.end && d.cls !== "sq-note" && !d.eol) classes.push(d.cls);
      const piece = escapeHtml(text.slice(a, b));
      html += classes.length ? `<span class="${classes.join(" ")}">${piece}</span>` : piece;
    }
    this.pre.innerHTML = html + "\n";
    const n = this.starts.length;
    let g = "";
    for (let i = 1; i <= n; i++) g += i + "\n";
    this.gutter.textContent = g;
    this.syncScroll();
  }

  syncScroll() {
    this.pre.scrollTop = this.ta.scrollTop;
    this.pre.scrollLeft = this.ta.scrollLeft;
    this.gutter.scrollTop = this.ta.scrollTop;
  }

  // The text offset under the mouse, from the monospace grid (tabs expanded to 4 columns).
  offsetAt(e) {
    const style = getComputedStyle(this.ta);
    const rect = this.ta.getBoundingClientRect();
    if (!this.charWidth) {
      const probe = document.createElement("span");
      probe.textContent = "0".repeat(100);
      probe.style.font = style.font;
      probe.style.visibility = "hidden";
      probe.style.position = "absolute";
      document.body.appendChild(probe);
      this.charWidth = probe.getBoundingClientRect().width / 100;
      probe.remove();
    }
    const lh = parseFloat(style.lineHeight);
    const y = e.clientY - rect.top - parseFloat(style.paddingTop) + this.ta.scrollTop;
    const x = e.clientX - rect.left - parseFloat(style.paddingLeft) + this.ta.scrollLeft;
    const line = Math.floor(y / lh) + 1;
    if (line < 1 || line > this.starts.length) return -1;
    const start = this.starts[line - 1];
    const end = line < this.starts.length ? this.starts[line] - 1 : this.text.length;
    let col = 0;
    for (let i = start; i < end; i++) {
      const w = this.text[i] === "\t" ? 4 - (col % 4) : 1;
      if (x < (col + w) * this.charWidth) return i;
      col += w;
    }
    return x < (col + 1) * this.charWidth ? end : -1; // the line's end (a squiggled blank there)
  }

  hover(e) {
    const off = this.offsetAt(e);
    const hit = off < 0 ? null : this.marks.find((m) => m.start <= off && off < m.end);
    if (!hit) { this.tooltip.hidden = true; return; }
    this.tooltip.innerHTML = `<span class="sev-${hit.severity}">${hit.severity}</span>: ` +
      escapeHtml(hit.message) + (hit.hint ? `<div class="hint">hint: ${escapeHtml(hit.hint)}</div>` : "");
    const box = this.root.getBoundingClientRect();
    this.tooltip.style.left = Math.min(e.clientX - box.left + 12, box.width - 300) + "px";
    this.tooltip.style.top = (e.clientY - box.top + 16) + "px";
    this.tooltip.hidden = false;
  }
}
