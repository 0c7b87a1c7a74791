/* inbetween flip-book player: plain JavaScript, no framework, nothing fetched.
 *
 * Data, all in JSON script elements (type application/json) written before this one:
 *   #ib-meta      {"width", "height", "fps", "title"}
 *   .ib-frame     one per drawing, in order: {"n": first frame number, "d": frames it lasts,
 *                 "svg": SVG text (absent: the previous record's drawing is held),
 *                 "ov": overlay SVG text, or "ovsame": 1 (the previous record's overlay)}
 *   #ib-data      {"frames": output frame count, "report": report.json or null,
 *                 "series": [[constraint name, [residual or null per output frame]], ...],
 *                 "moves": [[constraint name, [largest CV move (px) or null per output frame]], ...]
 *                 (only with --repair, for the constraints it repaired)}
 * Every text from the data reaches the page through textContent or setAttribute, never
 * as markup; SVG text is parsed as XML by DOMParser.
 */
(function () {
  "use strict";
  var SVGNS = "http://www.w3.org/2000/svg";
  var CACHE_SIZE = 64;

  function $(id) { return document.getElementById(id); }
  function readJson(el) { return JSON.parse(el.textContent); }
  function el(tag, attrs, text) {
    var e = document.createElement(tag);
    for (var k in attrs) { if (Object.prototype.hasOwnProperty.call(attrs, k)) e.setAttribute(k, attrs[k]); }
    if (text !== undefined) e.textContent = text;
    return e;
  }
  function svgEl(tag, attrs) {
    var e = document.createElementNS(SVGNS, tag);
    for (var k in attrs) { if (Object.prototype.hasOwnProperty.call(attrs, k)) e.setAttribute(k, String(attrs[k])); }
    return e;
  }
  function fmt(v) {
    if (v === null || v === undefined || !isFinite(v)) return "n/a";
    if (v === 0) return "0";
    var a = Math.abs(v);
    return (a < 1e-3 || a >= 1e5) ? v.toExponential(2) : String(Number(v.toPrecision(3)));
  }

  var meta = readJson($("ib-meta"));
  var data = readJson($("ib-data"));
  var report = data.report || null;
  var fps = meta.fps;

  // ---- frames: output frame i -> record holding its drawing, its overlay, its run of drawings
  var records = document.querySelectorAll("script.ib-frame");
  var numbers = [], drawingRec = [], overlayRec = [], runOf = [], runStart = [];
  var lastDrawing = -1, lastOverlay = -1;
  for (var r = 0; r < records.length; r++) {
    var rec = readJson(records[r]);
    if (rec.svg !== undefined) { lastDrawing = r; runStart.push(numbers.length); }
    var ov = rec.ov !== undefined ? r : (rec.ovsame ? lastOverlay : -1);
    lastOverlay = ov;
    for (var k = 0; k < rec.d; k++) {
      numbers.push(rec.n + k);
      drawingRec.push(lastDrawing);
      overlayRec.push(ov);
      runOf.push(runStart.length - 1);
    }
  }
  var count = numbers.length;
  var hasOverlay = overlayRec.some(function (o) { return o >= 0; });

  // ---- SVG parsing, a small cache of parsed roots (cloned for each use)
  var cache = new Map();
  function parsed(recIndex, field) {
    var key = field + recIndex;
    if (cache.has(key)) {
      var hit = cache.get(key);
      cache.delete(key);
      cache.set(key, hit);
      return hit.cloneNode(true);
    }
    var text = readJson(records[recIndex])[field];
    var doc = new DOMParser().parseFromString(text, "image/svg+xml");
    var root = doc.documentElement;
    var node;
    if (!root || root.namespaceURI !== SVGNS || root.localName !== "svg" ||
        doc.getElementsByTagName("parsererror").length) {
      node = el("div", { "class": "error" }, "frame " + readJson(records[recIndex]).n + ": not an SVG document");
    } else {
      node = document.importNode(root, true);
    }
    cache.set(key, node);
    if (cache.size > CACHE_SIZE) cache.delete(cache.keys().next().value);
    return node.cloneNode(true);
  }
  function isBackground(root, child) {
    if (child.localName !== "rect") return false;
    var w = child.getAttribute("width"), h = child.getAttribute("height");
    return Number(child.getAttribute("x") || 0) === 0 && Number(child.getAttribute("y") || 0) === 0 &&
      (w === "100%" || w === root.getAttribute("width")) && (h === "100%" || h === root.getAttribute("height"));
  }
  function keepBackground(root, keep) {  // keep=true: only the background; false: all but it
    if (root.localName !== "svg") return root;
    Array.prototype.slice.call(root.children).forEach(function (c) {
      if (c.localName === "defs") return;
      if (isBackground(root, c) !== keep) root.removeChild(c);
    });
    return root;
  }

  // ---- the stage
  var stage = $("stage"), viewport = $("viewport");
  var W = meta.width, H = meta.height;
  stage.style.width = W + "px";
  stage.style.height = H + "px";
  function setZoom(z) {
    stage.style.transform = z === 1 ? "" : "scale(" + z + ")";
    viewport.style.width = (W * z + 2) + "px";
    viewport.style.height = (H * z + 2) + "px";
  }

  var state = { cur: -1, playing: false, t0: 0, i0: 0, speed: 1 };
  var onionBox = $("onion"), onionN = $("onion-n"), overlayBox = $("overlay"), loopBox = $("loop");
  var scrub = $("scrub"), playBtn = $("play");
  scrub.max = String(Math.max(count - 1, 0));
  $("frame-count").textContent = count ? "(" + numbers[0] + "\u2013" + numbers[count - 1] + ")" : "";
  if (!hasOverlay) { $("overlay-label").hidden = true; }

  function layer(node, cls) {
    var old = node.getAttribute("class");
    node.setAttribute("class", old ? old + " " + cls : cls);
    return node;
  }
  function onionDepth() {
    var n = Math.floor(Number(onionN.value));
    return isFinite(n) ? Math.max(1, Math.min(12, n)) : 2;
  }
  function draw(i) {
    stage.textContent = "";
    if (count === 0) return;
    var drawing = drawingRec[i];
    if (onionBox.checked) {
      var n = onionDepth(), run = runOf[i];
      stage.appendChild(layer(keepBackground(parsed(drawing, "svg"), true), "background"));
      for (var d = n; d >= 1; d--) {
        var alpha = String(Number((0.6 * (1 - (d - 1) / (n + 1))).toFixed(3)));
        [[run - d, "prev"], [run + d, "next"]].forEach(function (pair) {
          if (pair[0] < 0 || pair[0] >= runStart.length) return;
          var g = layer(keepBackground(parsed(drawingRec[runStart[pair[0]]], "svg"), false), "ghost " + pair[1]);
          g.style.opacity = alpha;
          g.setAttribute("data-drawing", String(numbers[runStart[pair[0]]]));
          stage.appendChild(g);
        });
      }
      stage.appendChild(layer(keepBackground(parsed(drawing, "svg"), false), "frame"));
    } else {
      stage.appendChild(layer(parsed(drawing, "svg"), "frame"));
    }
    if (overlayBox.checked && overlayRec[i] >= 0) {
      stage.appendChild(layer(parsed(overlayRec[i], "ov"), "overlay"));
    }
  }

  function show(i, force) {
    if (count === 0) return;
    i = Math.max(0, Math.min(count - 1, Math.round(Number(i)) || 0));
    if (i === state.cur && !force) return;
    state.cur = i;
    draw(i);
    scrub.value = String(i);
    $("frame-number").textContent = String(numbers[i]);
    $("frame-time").textContent = ((numbers[i] - numbers[0]) / fps).toFixed(3) + " s";
    document.body.setAttribute("data-frame", String(numbers[i]));
    charts.forEach(function (c) { c.mark(i); });
  }
  function redraw() { show(state.cur, true); }

  // ---- playback
  function tick(now) {
    if (!state.playing) return;
    var steps = Math.floor((now - state.t0) / 1000 * fps * state.speed);
    var i = state.i0 + steps;
    if (i >= count) {
      if (loopBox.checked) { i = i % count; } else { show(count - 1); pause(); return; }
    }
    show(i);
    requestAnimationFrame(tick);
  }
  function restartClock() { state.t0 = performance.now(); state.i0 = state.cur; }
  function play() {
    if (state.playing || count < 2) return;
    if (state.cur >= count - 1 && !loopBox.checked) show(0);
    state.playing = true;
    restartClock();
    playBtn.textContent = "\u275a\u275a";
    playBtn.setAttribute("aria-label", "pause");
    requestAnimationFrame(tick);
  }
  function pause() {
    state.playing = false;
    playBtn.textContent = "\u25b6";
    playBtn.setAttribute("aria-label", "play");
  }
  function toggle() { if (state.playing) pause(); else play(); }
  function jump(i) { show(i); if (state.playing) restartClock(); }
  function step(delta) { pause(); show(state.cur + delta); }

  // ---- constraints: verdict, reasons, residual chart
  var VERDICT = { "guaranteed": "\u2713 guaranteed", "observed": "\u25cb observed",
    "repaired": "\u2713 repaired", "violated": "\u2717 violated", "broken-at-keys": "\u2717 broken at keys" };
  var CRITERIA = ["linear", "keys", "conformity", "unique"];
  function firstFailure(part) {
    var crit = part.criteria || {};
    var names = CRITERIA.concat(Object.keys(crit).filter(function (k) { return CRITERIA.indexOf(k) < 0; }));
    for (var j = 0; j < names.length; j++) {
      var c = crit[names[j]];
      if (c && !c.ok) return names[j] + ": " + c.reason;
    }
    return null;
  }

  function isNum(v) { return v !== null && v !== undefined && isFinite(v); }

  // values: residual per frame; moves (optional): the repair's largest CV move (px) per frame,
  // drawn as a second line against an axis of its own on the right
  function chart(values, tol, unit, moves) {
    var CW = 480, CH = 140, L = 56, R = moves ? 48 : 8, T = 8, B = 22;
    var finite = values.filter(function (v) { return v !== null && isFinite(v); });
    var hasTol = tol !== null && tol !== undefined && isFinite(tol);
    var all = finite.concat(hasTol ? [tol] : []);
    var lo = all.length ? Math.min.apply(null, all) : 0, hi = all.length ? Math.max.apply(null, all) : 1;
    var positive = all.filter(function (v) { return v > 0; });
    var log = lo >= 0 && positive.length > 0 && hi / Math.min.apply(null, positive) > 100;
    var y0, y1, ty;
    if (log) {
      y1 = Math.ceil(Math.log10(hi) + 1e-9);
      y0 = Math.floor(Math.log10(Math.min.apply(null, positive)) - 1e-9);
      if (y1 === y0) y1 = y0 + 1;
      var floor = Math.pow(10, y0);
      ty = function (v) { return T + (CH - T - B) * (y1 - Math.log10(Math.max(v, floor))) / (y1 - y0); };
    } else {
      y0 = Math.min(0, lo); y1 = hi > y0 ? hi : y0 + 1;
      y1 += (y1 - y0) * 0.05;
      ty = function (v) { return T + (CH - T - B) * (y1 - v) / (y1 - y0); };
    }
    var n = values.length;
    function tx(i) { return L + (CW - L - R) * (n > 1 ? i / (n - 1) : 0.5); }
    var svg = svgEl("svg", { "class": "chart", viewBox: "0 0 " + CW + " " + CH, width: CW, height: CH, role: "img" });
    svg.setAttribute("aria-label", "residual per frame" + (log ? ", log scale" : "") +
      (moves ? "; CV move (px) per frame" : ""));
    var axisTop = log ? Math.pow(10, y1) : y1, axisBottom = log ? Math.pow(10, y0) : y0;
    svg.appendChild(svgEl("line", { "class": "axis", x1: L, y1: T, x2: L, y2: CH - B }));
    svg.appendChild(svgEl("line", { "class": "axis", x1: L, y1: CH - B, x2: CW - R, y2: CH - B }));
    function label(x, y, text, anchor, cls) {
      var t = svgEl("text", { x: x, y: y, "text-anchor": anchor });
      if (cls) t.setAttribute("class", cls);
      t.textContent = text;
      svg.appendChild(t);
    }
    label(L - 4, T + 8, fmt(axisTop), "end");
    label(L - 4, CH - B, fmt(axisBottom), "end");
    label((L + CW - R) / 2, CH - 6, (unit || "residual") + (log ? ", log scale" : ""), "middle");
    if (n) {
      label(L, CH - 6, "frame " + numbers[0], "start");
      label(CW - R, CH - 6, String(numbers[Math.min(n, count) - 1]), "end");
    }
    if (hasTol) {
      var yt = ty(tol);
      svg.appendChild(svgEl("line", { "class": "tol", x1: L, y1: yt, x2: CW - R, y2: yt }));
      label(CW - R - 2, yt - 3, "tolerance " + fmt(tol), "end", "tol-label");
    }
    var d = "", pen = false;
    values.forEach(function (v, i) {
      if (v === null || !isFinite(v)) { pen = false; return; }
      d += (pen ? "L" : "M") + tx(i).toFixed(2) + " " + ty(v).toFixed(2);
      pen = true;
    });
    if (d) svg.appendChild(svgEl("path", { "class": "series", d: d }));
    var points = svgEl("g", {});
    values.forEach(function (v, i) {
      if (v === null || !isFinite(v)) return;
      var c = svgEl("circle", { "class": "pt" + (hasTol && v > tol ? " over" : ""), cx: tx(i).toFixed(2),
        cy: ty(v).toFixed(2), r: n > 200 ? 1.5 : 3, "data-index": i });
      var title = svgEl("title", {});
      title.textContent = "frame " + numbers[i] + ": " + fmt(v) + " " + (unit || "");
      c.appendChild(title);
      points.appendChild(c);
    });
    svg.appendChild(points);
    var my = null;
    if (moves) {
      var mfinite = moves.filter(isNum);
      var mhi = mfinite.length ? Math.max.apply(null, mfinite) : 0;
      var mtop = mhi > 0 ? mhi * 1.05 : 1;
      my = function (v) { return T + (CH - T - B) * (mtop - v) / mtop; };
      var xr = CW - R;
      svg.appendChild(svgEl("line", { "class": "axis move-axis", x1: xr, y1: T, x2: xr, y2: CH - B }));
      label(xr + 4, T + 8, fmt(mtop), "start", "move-label");
      label(xr + 4, CH - B, "0", "start", "move-label");
      var side = svgEl("text", { "class": "move-label move-title", x: 0, y: 0, "text-anchor": "middle",
        transform: "translate(" + (CW - 6) + " " + ((T + CH - B) / 2) + ") rotate(-90)" });
      side.textContent = "CV move (px)";
      svg.appendChild(side);
      var md = "", mpen = false;
      moves.forEach(function (v, i) {
        if (!isNum(v)) { mpen = false; return; }
        md += (mpen ? "L" : "M") + tx(i).toFixed(2) + " " + my(v).toFixed(2);
        mpen = true;
      });
      if (md) svg.appendChild(svgEl("path", { "class": "moves", d: md }));
      var mpoints = svgEl("g", { "class": "move-points" });
      moves.forEach(function (v, i) {
        if (!isNum(v)) return;
        var c = svgEl("circle", { "class": "mv", cx: tx(i).toFixed(2), cy: my(v).toFixed(2),
          r: n > 200 ? 1 : 2, "data-index": i });
        var title = svgEl("title", {});
        title.textContent = "frame " + numbers[i] + ": CV move " + fmt(v) + " px";
        c.appendChild(title);
        mpoints.appendChild(c);
      });
      svg.appendChild(mpoints);
    }
    var cursor = svgEl("line", { "class": "cursor", x1: 0, y1: T, x2: 0, y2: CH - B });
    var ring = svgEl("circle", { "class": "mark", r: 5, cx: -10, cy: -10 });
    var mring = moves ? svgEl("circle", { "class": "mark move-mark", r: 4, cx: -10, cy: -10 }) : null;
    svg.appendChild(cursor);
    svg.appendChild(ring);
    if (mring) svg.appendChild(mring);
    svg.addEventListener("click", function (ev) {
      var target = ev.target.closest ? ev.target.closest("[data-index]") : null;
      if (target) { jump(Number(target.getAttribute("data-index"))); return; }
      var box = svg.getBoundingClientRect();
      var x = (ev.clientX - box.left) * CW / box.width;
      if (n > 0) jump(Math.round((x - L) / (CW - L - R) * (n - 1)));
    });
    return {
      node: svg,
      mark: function (i) {
        var x = tx(i).toFixed(2);
        cursor.setAttribute("x1", x); cursor.setAttribute("x2", x);
        if (mring) {
          var m = moves[i];
          if (isNum(m)) { mring.setAttribute("cx", x); mring.setAttribute("cy", my(m).toFixed(2)); }
          else mring.setAttribute("cx", "-10");
        }
        var v = values[i];
        if (!isNum(v)) { ring.setAttribute("cx", "-10"); return; }
        ring.setAttribute("cx", x); ring.setAttribute("cy", ty(v).toFixed(2));
      }
    };
  }

  var charts = [];
  function panel(c, values, moves) {
    var box = el("section", { "class": "constraint " + (c.verdict || "unknown") });
    var h = el("h2", {});
    if (c.verdict) h.appendChild(el("span", { "class": "badge" }, VERDICT[c.verdict] || c.verdict));
    h.appendChild(el("span", { "class": "name" }, c.name));
    if (c.kind) h.appendChild(el("span", { "class": "kind" }, c.kind));
    box.appendChild(h);
    if (c.max_residual !== undefined) {
      box.appendChild(el("p", { "class": "figures" }, "max " + fmt(c.max_residual) + " " + (c.unit || "") +
        " at frame " + c.worst_frame + " (tolerance " + fmt(c.tolerance) + ")"));
    }
    var repairs = (c.parts || []).filter(function (p) { return p.repair; });
    if (repairs.length) {
      var worst = repairs.reduce(function (a, p) {
        return isNum(p.repair.max_correction) && (!isNum(a.repair.max_correction) ||
          p.repair.max_correction > a.repair.max_correction) ? p : a;
      });
      box.appendChild(el("p", { "class": "figures repair" }, "repair moved CVs by up to " +
        fmt(worst.repair.max_correction) + " px at frame " + worst.repair.frame));
    }
    if (values) {
      var now = el("p", { "class": "now" });
      box.appendChild(now);
      var ch = chart(values, c.tolerance, c.unit, moves || null);
      box.appendChild(ch.node);
      charts.push({ mark: function (i) {
        ch.mark(i);
        now.textContent = "frame " + numbers[i] + ": " + fmt(values[i]) + " " + (c.unit || "") +
          (moves ? " \u00b7 CV move " + fmt(moves[i]) + " px" : "");
      } });
    } else {
      box.appendChild(el("p", { "class": "empty" }, "no residuals per frame"));
    }
    var parts = c.parts || [];
    var reasons = el("ul", { "class": "reasons" });
    parts.forEach(function (p) {
      var why = p.verdict !== "guaranteed" ? firstFailure(p) : null;
      if (why) reasons.appendChild(el("li", {}, p.label + ": " + why));
      if (p.repair && p.repair.failed) {
        reasons.appendChild(el("li", {}, p.label + ": repair not enough: " + p.repair.failed));
      }
    });
    if (reasons.children.length) box.appendChild(reasons);
    if (parts.length) {
      var details = el("details", {});
      details.appendChild(el("summary", {}, parts.length + (parts.length === 1 ? " part" : " parts") + ", criteria"));
      var table = el("table", {});
      parts.forEach(function (p) {
        var row = el("tr", {});
        row.appendChild(el("td", {}, p.label));
        row.appendChild(el("td", {}, VERDICT[p.verdict] || p.verdict));
        row.appendChild(el("td", {}, "max " + fmt(p.max_residual) + " " + (p.unit || "")));
        table.appendChild(row);
        if (p.repair) {
          var rr = el("tr", { "class": "repair" });
          rr.appendChild(el("td", {}, "\u00a0\u00a0repair"));
          var what = el("td", {}, "moved CVs by up to " + fmt(p.repair.max_correction) + " px (frame " +
            p.repair.frame + "), residual after " + fmt(p.repair.residual_after) + " " + (p.unit || "") +
            (p.repair.failed ? "; not enough: " + p.repair.failed : ""));
          what.colSpan = 2;
          rr.appendChild(what);
          table.appendChild(rr);
        }
        Object.keys(p.criteria || {}).forEach(function (name) {
          var cr = p.criteria[name];
          var r2 = el("tr", {});
          r2.appendChild(el("td", {}, "\u00a0\u00a0" + (cr.ok ? "\u2713 " : "\u2717 ") + name));
          var reason = el("td", {}, cr.reason);
          reason.colSpan = 2;
          r2.appendChild(reason);
          table.appendChild(r2);
        });
      });
      details.appendChild(table);
      box.appendChild(details);
    }
    return box;
  }

  function buildPanels() {
    var aside = $("constraints");
    var byName = new Map();
    (data.series || []).forEach(function (pair) { byName.set(pair[0], pair[1]); });
    var movesOf = new Map();
    (data.moves || []).forEach(function (pair) { movesOf.set(pair[0], pair[1]); });
    var shown = new Set();
    var constraints = report && report.constraints ? report.constraints : [];
    constraints.forEach(function (c) {
      shown.add(c.name);
      aside.appendChild(panel(c, byName.has(c.name) ? byName.get(c.name) : null, movesOf.get(c.name)));
    });
    byName.forEach(function (values, name) {
      if (!shown.has(name)) aside.appendChild(panel({ name: name }, values, movesOf.get(name)));
    });
    if (!aside.children.length) aside.appendChild(el("p", { "class": "empty" }, "No constraints."));
    if (report && report.summary) {
      var s = report.summary;
      $("summary").textContent = (report.scene ? report.scene + ": " : "") + s.total + " constraints: " +
        s.guaranteed + " guaranteed, " + s.observed + " observed, " +
        (s.repaired !== undefined ? s.repaired + " repaired, " : "") + s.violated + " violated, " +
        s["broken-at-keys"] + " broken at keys \u00b7 " + count + " frames at " + fps + " fps";
    } else {
      $("summary").textContent = count + " frames at " + fps + " fps";
    }
  }

  // ---- wiring
  playBtn.addEventListener("click", toggle);
  scrub.addEventListener("input", function () { jump(Number(scrub.value)); });
  $("speed").addEventListener("change", function () { state.speed = Number(this.value) || 1; restartClock(); });
  $("zoom").addEventListener("change", function () { setZoom(Number(this.value) || 1); });
  onionBox.addEventListener("change", redraw);
  onionN.addEventListener("input", function () { if (onionBox.checked) redraw(); });
  overlayBox.addEventListener("change", redraw);
  document.addEventListener("keydown", function (ev) {
    var t = ev.target, tag = t && t.tagName;
    if (tag === "SELECT" || (tag === "INPUT" && t.type === "number") || ev.ctrlKey || ev.metaKey || ev.altKey) return;
    var big = ev.shiftKey ? 10 : 1;
    switch (ev.key) {
      case "ArrowRight": step(big); break;
      case "ArrowLeft": step(-big); break;
      case "Home": step(-count); break;
      case "End": step(count); break;
      case " ":
        if (tag === "BUTTON" || (tag === "INPUT" && t.type === "checkbox")) return;
        toggle(); break;
      case "o": case "O": onionBox.checked = !onionBox.checked; redraw(); break;
      case "v": case "V": if (hasOverlay) { overlayBox.checked = !overlayBox.checked; redraw(); } break;
      default: return;
    }
    ev.preventDefault();
  });

  setZoom(1);
  buildPanels();
  show(0, true);
  window.inbetweenPlayer = {
    show: jump, play: play, pause: pause, count: count, numbers: numbers,
    current: function () { return state.cur; }
  };
})();
