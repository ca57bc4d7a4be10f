// beadpath viewer: draws the data in <script id="beadpath-data"> on a canvas.
// Our own small script (no libraries, no network). World coordinates are mm, y up.
// window.beadpathView exposes counts and state for tests.
(function () {
  "use strict";
  var t0 = performance.now();
  var D = JSON.parse(document.getElementById("beadpath-data").textContent);

  function bytes(b64) {
    var s = atob(b64), n = s.length, u = new Uint8Array(n);
    for (var i = 0; i < n; i++) u[i] = s.charCodeAt(i);
    return u.buffer;
  }
  var P = new Float32Array(bytes(D.points));
  var OFF = new Uint32Array(bytes(D.offsets));
  var RAW = new Uint8Array(bytes(D.kinds)), GS = new Uint32Array(bytes(D.group_starts));
  var REF = new Int32Array(bytes(D.refs));
  var N = D.moves, G = D.group_info, L = D.layers, OB = D.obstacles;
  // per move: its kind (bit 16 set: it starts at the point before its own), the index
  // of its first point, its group and layer (the groups' moves are consecutive)
  var KIND = new Uint8Array(N), START = new Uint32Array(N), GROUP = new Int32Array(N), LAYER = new Int32Array(N);
  for (var gi0 = 0; gi0 < G.length; gi0++) {
    for (var k1 = GS[gi0]; k1 < GS[gi0 + 1]; k1++) { GROUP[k1] = gi0; LAYER[k1] = G[gi0].layer || 0; }
  }
  for (var k2 = 0; k2 < N; k2++) { KIND[k2] = RAW[k2] & 15; START[k2] = RAW[k2] & 16 ? OFF[k2] - 1 : OFF[k2]; }
  var TEXTS = null; // the program's statements, unpacked after the first frame
  function unpackTexts() {
    if (!D.texts_gzip || typeof DecompressionStream === "undefined") return;
    var stream = new Blob([bytes(D.texts_gzip)]).stream().pipeThrough(new DecompressionStream("gzip"));
    new Response(stream).text().then(function (t) { TEXTS = t.split("\n"); api.texts = TEXTS.length; });
  }
  var KIND_NAMES = ["printing", "travel", "lifted travel", "no path"];

  var $ = function (id) { return document.getElementById(id); };
  var canvas = $("view"), ctx = canvas.getContext("2d");
  var tip = $("tip"), info = $("info"), legend = $("legend");
  document.title = "beadpath view: " + D.title;
  $("title").textContent = D.title;

  // ------------------------------------------------------------------ state
  var state = { scale: 1, tx: 0, ty: 0, layer: -1, colour: "leg", hover: -1, selected: -1 };
  var W = 0, H = 0, DPR = window.devicePixelRatio || 1;
  var api = (window.beadpathView = {
    moves: N, groups: G.length, layers: L.length,
    legs: G.filter(function (g) { return g.kind === "leg" || g.kind === "run"; }).length,
    obstacles: OB.count, drawnMoves: 0, drawnObstacles: 0, frames: 0,
    state: state, readyMs: null, parseMs: null,
  });

  // ------------------------------------------------------------------ colours
  var PALETTE = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                 "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#393b79"];
  var VIRIDIS = [[68, 1, 84], [72, 40, 120], [62, 74, 137], [49, 104, 142], [38, 130, 142],
                 [31, 158, 137], [53, 183, 121], [109, 205, 89], [180, 222, 44], [253, 231, 37]];
  var BUCKETS = 24;
  // most moves shown with their bead footprint and thicker centre lines (see draw)
  var FOOTPRINT_MAX = 20000;
  function ramp(t) {
    t = Math.max(0, Math.min(1, t)) * (VIRIDIS.length - 1);
    var i = Math.min(VIRIDIS.length - 2, Math.floor(t)), f = t - i, a = VIRIDIS[i], b = VIRIDIS[i + 1];
    return "rgb(" + [0, 1, 2].map(function (k) { return Math.round(a[k] + f * (b[k] - a[k])); }).join(",") + ")";
  }
  var BUCKET_COLOURS = [];
  for (var bi = 0; bi < BUCKETS; bi++) BUCKET_COLOURS.push(ramp(bi / (BUCKETS - 1)));

  function margin(g) {
    var m = g.metrics || {};
    if (m.min_clearance === undefined || g.clearance === null || g.clearance === undefined) return null;
    return m.min_clearance === null ? null : m.min_clearance - g.clearance;
  }
  // colour modes: categorical (leg, layer, kind) or a number per group
  var metricNames = {};
  G.forEach(function (g) {
    if (g.kind === "travel") return;
    Object.keys(g.metrics || {}).forEach(function (k) {
      if (typeof g.metrics[k] === "number") metricNames[k] = true;
    });
  });
  var select = $("colour");
  function option(value, text) {
    var o = document.createElement("option");
    o.value = value; o.textContent = text; select.appendChild(o);
  }
  option("leg", "by leg"); option("layer", "by layer"); option("kind", "print / travel");
  if (G.some(function (g) { return margin(g) !== null; })) option("margin", "by clearance margin");
  Object.keys(metricNames).sort().forEach(function (k) { option("m:" + k, "by metric: " + k); });

  function groupValue(g, mode) {
    if (mode === "margin") return margin(g);
    if (mode.slice(0, 2) === "m:") { var v = (g.metrics || {})[mode.slice(2)]; return typeof v === "number" ? v : null; }
    return null;
  }
  var range = null; // [lo, hi] of the numeric mode
  function computeRange(mode) {
    var lo = Infinity, hi = -Infinity;
    G.forEach(function (g) {
      if (g.kind === "travel") return;
      var v = groupValue(g, mode);
      if (v !== null && isFinite(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
    });
    return lo <= hi ? [lo, hi] : null;
  }
  // the batch (colour) of move k: an index into batchColours; -1 = the neutral grey
  function batchOf(k, mode) {
    var kind = KIND[k];
    if (kind === 3) return -3;
    if (kind !== 0) return -2;
    var gi = GROUP[k], g = G[gi];
    if (mode === "leg") return gi % PALETTE.length;
    if (mode === "layer") return LAYER[k] % PALETTE.length;
    if (mode === "kind") return 0;
    var v = groupValue(g, mode);
    if (v === null || !range) return -1;
    var t = range[1] > range[0] ? (v - range[0]) / (range[1] - range[0]) : 0.5;
    return Math.round(t * (BUCKETS - 1));
  }
  function batchColour(b, mode) {
    if (b === -1) return "#999999";
    if (b === -2) return "#888888";
    if (b === -3) return "#e31a1c";
    if (mode === "leg" || mode === "layer" || mode === "kind") return PALETTE[b];
    return BUCKET_COLOURS[b];
  }

  // ------------------------------------------------------------------ layers
  function shown(k) {
    return state.layer < 0 || LAYER[k] === state.layer;
  }
  function below(k) {
    return state.layer >= 0 && LAYER[k] < state.layer;
  }
  function obstacleShown(z) {
    if (!z || state.layer < 0) return true;
    var band = L[state.layer] && L[state.layer].band;
    return !band || (z[0] <= band[1] && band[0] <= z[1]);
  }

  // ------------------------------------------------------------------ cached paths
  var paths = null; // {batches: [{colour, width, centre: Path2D, bead: Path2D, kind}], context: Path2D}
  function addMove(path, k) {
    var a = START[k], b = OFF[k + 1];
    path.moveTo(P[2 * a], P[2 * a + 1]);
    for (var i = a + 1; i < b; i++) path.lineTo(P[2 * i], P[2 * i + 1]);
  }
  function buildPaths() {
    var mode = state.colour;
    range = (mode === "margin" || mode.slice(0, 2) === "m:") ? computeRange(mode) : null;
    var batches = {}, context = new Path2D(), drawn = 0;
    var showTravel = $("travels").checked;
    for (var k = 0; k < N; k++) {
      if (below(k)) { if (KIND[k] === 0) addMove(context, k); continue; }
      if (!shown(k)) continue;
      if ((KIND[k] === 1 || KIND[k] === 2) && !showTravel) continue;
      var b = batchOf(k, mode), g = G[GROUP[k]];
      var width = KIND[k] === 0 ? (g.bead_width || 0) : 0;
      var key = b + "|" + width + "|" + KIND[k];
      var batch = batches[key];
      if (!batch) {
        batch = batches[key] = { colour: batchColour(b, mode), width: width, kind: KIND[k], centre: new Path2D() };
      }
      addMove(batch.centre, k);
      drawn++;
    }
    paths = { batches: Object.keys(batches).map(function (key) { return batches[key]; }), context: context };
    api.drawnMoves = drawn;
    drawLegend(mode);
  }

  var obstaclePaths = null;
  function ring(path, pts) {
    path.moveTo(pts[0][0], pts[0][1]);
    for (var i = 1; i < pts.length; i++) path.lineTo(pts[i][0], pts[i][1]);
    path.closePath();
  }
  function buildObstacles() {
    // circles and polygons in two paths, each filled with the non-zero rule (every ring
    // counter-clockwise, holes clockwise), so overlapping obstacles never cancel out
    var fill = new Path2D(), fillPolygons = new Path2D(), zoneFill = new Path2D(), zoneStroke = new Path2D();
    var thick = [], rasters = [];
    var c = D.clearance || 0, drawn = 0, labels = [];
    var lists = OB.lists || {};
    Object.keys(lists).forEach(function (kind) {
      var list = lists[kind];
      list.shapes.forEach(function (s, i) {
        if (!obstacleShown(list.z && list.z[i])) return;
        var kept = list.kept[i], id = list.first + i;
        drawn++;
        if (kind === "circles") {
          var r = Math.max(s[2], 0);
          fill.moveTo(s[0] + r, s[1]); fill.arc(s[0], s[1], r, 0, 2 * Math.PI);
          if (kept && c > 0) { zoneFill.moveTo(s[0] + r + c, s[1]); zoneFill.arc(s[0], s[1], r + c, 0, 2 * Math.PI); }
          labels.push([s[0], s[1], id, r]);
        } else if (kind === "polygons" || kind === "regions") {
          var rings = kind === "polygons" ? [s] : s;
          rings.forEach(function (pts) { ring(fillPolygons, pts); if (kept && c > 0) ring(zoneStroke, pts); });
          labels.push(centre(rings[0]).concat([id, 0]));
        } else if (kind === "polylines") {
          thick.push({ line: s.line, width: s.width, kept: kept });
          labels.push(s.line[Math.floor(s.line.length / 2)].concat([id, 0]));
        } else if (kind === "rasters") {
          rasters.push({ s: s, image: rasterImage(s) });
          labels.push([s.origin[0], s.origin[1], id, 0]);
        }
      });
    });
    obstaclePaths = { fill: fill, fillPolygons: fillPolygons, zoneFill: zoneFill, zoneStroke: zoneStroke, thick: thick, rasters: rasters, labels: labels };
    api.drawnObstacles = drawn;
  }
  function centre(pts) {
    var x = 0, y = 0;
    pts.forEach(function (p) { x += p[0]; y += p[1]; });
    return [x / pts.length, y / pts.length];
  }
  function rasterImage(s) {
    var bits = new Uint8Array(bytes(s.bits)), off = document.createElement("canvas");
    off.width = s.cols; off.height = s.rows;
    var octx = off.getContext("2d"), img = octx.createImageData(s.cols, s.rows);
    for (var i = 0; i < s.rows; i++) for (var j = 0; j < s.cols; j++) {
      var k = i * s.cols + j;
      if (bits[k >> 3] & (128 >> (k & 7))) {
        var p = 4 * ((s.rows - 1 - i) * s.cols + j); // row 0 is the bottom
        img.data[p] = 90; img.data[p + 1] = 90; img.data[p + 2] = 90; img.data[p + 3] = 255;
      }
    }
    octx.putImageData(img, 0, 0);
    return off;
  }

  // ------------------------------------------------------------------ drawing
  function extent() {
    var x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
    for (var i = 0; i < P.length; i += 2) {
      if (P[i] < x0) x0 = P[i]; if (P[i] > x1) x1 = P[i];
      if (P[i + 1] < y0) y0 = P[i + 1]; if (P[i + 1] > y1) y1 = P[i + 1];
    }
    if (D.workspace) { x0 = Math.min(x0, 0); y0 = Math.min(y0, 0); x1 = Math.max(x1, D.workspace[0]); y1 = Math.max(y1, D.workspace[1]); }
    if (!(x0 <= x1)) { x0 = 0; y0 = 0; x1 = 100; y1 = 100; }
    if (x1 - x0 < 1e-9) { x0 -= 1; x1 += 1; }
    if (y1 - y0 < 1e-9) { y0 -= 1; y1 += 1; }
    return [x0, y0, x1, y1];
  }
  var EXT = null;
  function fit() {
    var e = EXT, pad = 20;
    state.scale = Math.min((W - 2 * pad) / (e[2] - e[0]), (H - 2 * pad) / (e[3] - e[1]));
    state.tx = (W - state.scale * (e[0] + e[2])) / 2;
    state.ty = (H + state.scale * (e[1] + e[3])) / 2;
  }
  function toWorld(sx, sy) {
    return [(sx - state.tx) / state.scale, (state.ty - sy) / state.scale];
  }
  function world() {
    ctx.setTransform(DPR * state.scale, 0, 0, -DPR * state.scale, DPR * state.tx, DPR * state.ty);
  }
  function draw() {
    var s = state.scale, px = 1 / s, hair = 1 / (s * DPR);
    ctx.setTransform(DPR, 0, 0, DPR, 0, 0);
    ctx.fillStyle = "#ffffff"; ctx.fillRect(0, 0, W, H);
    world();
    if (D.workspace) {
      ctx.strokeStyle = "#bbbbbb"; ctx.lineWidth = px; ctx.setLineDash([6 * px, 4 * px]);
      ctx.strokeRect(0, 0, D.workspace[0], D.workspace[1]); ctx.setLineDash([]);
    }
    var o = obstaclePaths, c = D.clearance || 0;
    if ($("zones").checked && c > 0) {
      ctx.fillStyle = "rgba(255, 190, 120, 0.35)"; ctx.strokeStyle = "rgba(255, 190, 120, 0.35)";
      ctx.fill(o.zoneFill, "nonzero");
      // a polygon grown by c: the polygon and its outline stroked 2 c wide, round joins
      ctx.fill(o.zoneStroke, "nonzero");
      ctx.lineWidth = 2 * c; ctx.lineJoin = "round"; ctx.stroke(o.zoneStroke);
      ctx.lineCap = "round";
      o.thick.forEach(function (t) { if (t.kept) { ctx.lineWidth = t.width + 2 * c; strokeLine(t.line); } });
    }
    ctx.fillStyle = "#5a5a5a"; ctx.strokeStyle = "#5a5a5a";
    ctx.fill(o.fill, "nonzero");
    ctx.fill(o.fillPolygons, "nonzero");
    ctx.lineCap = "round"; ctx.lineJoin = "round";
    o.thick.forEach(function (t) { ctx.lineWidth = Math.max(t.width, px); strokeLine(t.line); });
    o.rasters.forEach(function (r) {
      var s2 = r.s;
      ctx.save();
      ctx.translate(s2.origin[0], s2.origin[1]); ctx.rotate(s2.yaw);
      ctx.scale(s2.resolution, -s2.resolution); ctx.imageSmoothingEnabled = false;
      ctx.drawImage(r.image, 0, -s2.rows);
      ctx.restore();
    });
    // layers below the shown one, faint
    ctx.strokeStyle = "rgba(0, 0, 0, 0.15)"; ctx.lineWidth = hair; ctx.stroke(paths.context);
    // the footprint only while few enough moves are shown: thick strokes of 10^5 moves
    // take seconds to fill (the hairlines below take milliseconds)
    var bead = $("bead").checked && api.drawnMoves <= FOOTPRINT_MAX;
    api.footprint = bead;
    if (bead) {
      paths.batches.forEach(function (b) {
        if (b.kind !== 0 || !(b.width > 0)) return;
        ctx.globalAlpha = 0.35; ctx.strokeStyle = b.colour; ctx.lineWidth = b.width; ctx.stroke(b.centre);
      });
      ctx.globalAlpha = 1;
    }
    paths.batches.forEach(function (b) {
      ctx.strokeStyle = b.colour;
      ctx.lineWidth = b.kind === 0 && api.drawnMoves <= FOOTPRINT_MAX ? 1.5 * px : hair;
      if (b.kind !== 0) ctx.setLineDash(b.kind === 3 ? [6 * px, 4 * px] : [3 * px, 3 * px]);
      ctx.stroke(b.centre);
      ctx.setLineDash([]);
    });
    // the hovered and selected moves
    [[state.hover, "#000000", 4], [state.selected, "#ff00ff", 5]].forEach(function (h) {
      if (h[0] < 0) return;
      var p = new Path2D(); addMove(p, h[0]);
      ctx.strokeStyle = h[1]; ctx.lineWidth = h[2] * px; ctx.stroke(p);
    });
    if (state.hover >= 0 && KIND[state.hover] === 0) {
      // the whole hovered leg, outlined
      var gi = GROUP[state.hover], leg = new Path2D();
      for (var k = groupStart[gi]; k < N && GROUP[k] === gi; k++) addMove(leg, k);
      ctx.strokeStyle = "rgba(0, 0, 0, 0.6)"; ctx.lineWidth = 3 * px; ctx.stroke(leg);
    }
    ctx.setTransform(DPR, 0, 0, DPR, 0, 0);
    if ($("ids").checked) drawLabels();
    drawScale();
    api.frames++;
  }
  function strokeLine(pts) {
    ctx.beginPath(); ctx.moveTo(pts[0][0], pts[0][1]);
    for (var i = 1; i < pts.length; i++) ctx.lineTo(pts[i][0], pts[i][1]);
    ctx.stroke();
  }
  function drawLabels() {
    var vis = [];
    obstaclePaths.labels.forEach(function (l) {
      var x = state.tx + state.scale * l[0], y = state.ty - state.scale * l[1];
      if (x >= 0 && y >= 0 && x <= W && y <= H) vis.push([x, y, l[2]]);
    });
    if (vis.length > 400) return; // too many to read: zoom in
    ctx.font = "11px sans-serif"; ctx.textAlign = "center"; ctx.textBaseline = "middle";
    ctx.lineWidth = 3; ctx.strokeStyle = "rgba(255,255,255,0.85)"; ctx.fillStyle = "#202020";
    vis.forEach(function (v) { ctx.strokeText(String(v[2]), v[0], v[1]); ctx.fillText(String(v[2]), v[0], v[1]); });
  }
  function drawScale() {
    var target = 100 / state.scale, p = Math.pow(10, Math.floor(Math.log10(target)));
    var len = [1, 2, 5, 10].map(function (m) { return m * p; }).filter(function (v) { return v <= target; }).pop() || p;
    var px = len * state.scale, x = 16, y = H - 16;
    ctx.strokeStyle = "#000"; ctx.lineWidth = 2; ctx.beginPath();
    ctx.moveTo(x, y - 5); ctx.lineTo(x, y); ctx.lineTo(x + px, y); ctx.lineTo(x + px, y - 5); ctx.stroke();
    ctx.fillStyle = "#000"; ctx.font = "12px sans-serif"; ctx.textAlign = "left"; ctx.textBaseline = "bottom";
    ctx.fillText(len >= 1000 ? len / 1000 + " m" : len + " mm", x + 4, y - 3);
  }
  function drawLegend(mode) {
    legend.textContent = "";
    function row(colour, text) {
      var d = document.createElement("div"), sw = document.createElement("span");
      sw.className = "swatch"; sw.style.background = colour; d.appendChild(sw);
      d.appendChild(document.createTextNode(text)); legend.appendChild(d);
    }
    if (range) {
      var bar = document.createElement("div");
      bar.className = "ramp";
      bar.style.background = "linear-gradient(to right," + VIRIDIS.map(function (c) { return "rgb(" + c.join(",") + ")"; }).join(",") + ")";
      legend.appendChild(bar);
      var lab = document.createElement("div");
      lab.textContent = fmt(range[0]) + " … " + fmt(range[1]) + (mode === "margin" ? " mm (min clearance − clearance)" : "");
      legend.appendChild(lab);
    } else if (mode === "kind") {
      row(PALETTE[0], "printing");
    } else {
      row(PALETTE[0], mode === "leg" ? "one colour per leg (cycling)" : "one colour per layer (cycling)");
    }
    if ($("bead").checked && api.drawnMoves > FOOTPRINT_MAX) {
      var note = document.createElement("div");
      note.textContent = "bead footprint off: " + api.drawnMoves + " moves shown (at most " + FOOTPRINT_MAX + "); choose a layer";
      legend.appendChild(note);
    }
    row("#888888", "travel (dashed)");
    row("#e31a1c", "no path (start to goal, dashed)");
    row("#5a5a5a", "obstacle");
    row("rgba(255, 190, 120, 0.6)", "clearance zone (" + fmt(D.clearance) + " mm)");
  }
  function fmt(v) {
    if (v === null || v === undefined) return "–";
    if (typeof v !== "number") return String(v);
    return Math.abs(v) >= 1000 || Number.isInteger(v) ? String(Math.round(v * 1000) / 1000) : v.toPrecision(4);
  }

  // ------------------------------------------------------------------ picking
  var groupStart = new Int32Array(G.length).fill(-1);
  for (var g0 = 0; g0 < G.length; g0++) groupStart[g0] = GS[g0];
  function segDist(px, py, ax, ay, bx, by) {
    var dx = bx - ax, dy = by - ay, l = dx * dx + dy * dy, t = l > 0 ? ((px - ax) * dx + (py - ay) * dy) / l : 0;
    t = Math.max(0, Math.min(1, t));
    var qx = ax + t * dx - px, qy = ay + t * dy - py;
    return Math.sqrt(qx * qx + qy * qy);
  }
  // the nearest shown move within 6 px (or half its bead) of the cursor, printing moves
  // first: a scan of every
  // chord with a box test first (a few ms for 10^5 moves, and nothing to build)
  function pick(sx, sy) {
    var w = toWorld(sx, sy), tol = 6 / state.scale, best = -1, bestD = Infinity;
    var showTravel = $("travels").checked, px = w[0], py = w[1];
    for (var k = 0; k < N; k++) {
      if (!shown(k) || ((KIND[k] === 1 || KIND[k] === 2) && !showTravel)) continue;
      var reach = KIND[k] === 0 ? Math.max(tol, (G[GROUP[k]].bead_width || 0) / 2) : tol;
      for (var i = START[k]; i < OFF[k + 1] - 1; i++) {
        var ax = P[2 * i], ay = P[2 * i + 1], bx = P[2 * i + 2], by = P[2 * i + 3];
        if (px < Math.min(ax, bx) - reach || px > Math.max(ax, bx) + reach ||
            py < Math.min(ay, by) - reach || py > Math.max(ay, by) + reach) continue;
        var d = segDist(px, py, ax, ay, bx, by);
        // a printing move under the cursor wins over a travel along it
        var score = KIND[k] === 0 ? d : d + tol;
        if (d <= reach && score < bestD) { bestD = score; best = k; }
      }
    }
    return best;
  }
  function pickObstacle(sx, sy) {
    var w = toWorld(sx, sy), lists = OB.lists || {}, c = lists.circles, p = lists.polygons;
    if (c) for (var i = 0; i < c.shapes.length; i++) {
      var s = c.shapes[i];
      if (obstacleShown(c.z && c.z[i]) && Math.hypot(w[0] - s[0], w[1] - s[1]) <= Math.max(s[2], 4 / state.scale)) return ["circle", c.first + i, i];
    }
    if (p) for (var j = 0; j < p.shapes.length; j++) {
      if (obstacleShown(p.z && p.z[j]) && inside(w, p.shapes[j])) return ["polygon", p.first + j, j];
    }
    var r = lists.regions;
    if (r) for (var q = 0; q < r.shapes.length; q++) {
      if (obstacleShown(r.z && r.z[q]) && inside(w, r.shapes[q][0])) return ["region", r.first + q, q];
    }
    return null;
  }
  function inside(pt, ring) {
    var x = pt[0], y = pt[1], c = false;
    for (var i = 0, j = ring.length - 1; i < ring.length; j = i++) {
      var a = ring[i], b = ring[j];
      if ((a[1] > y) !== (b[1] > y) && x < ((b[0] - a[0]) * (y - a[1])) / (b[1] - a[1]) + a[0]) c = !c;
    }
    return c;
  }

  // ------------------------------------------------------------------ text of a move
  function describeGroup(g) {
    var lines = [g.label];
    if (g.status && g.status !== "exact") lines.push("status: " + g.status + (g.reason ? " (" + g.reason + ")" : ""));
    if (g.structure !== undefined) lines.push("structure: " + g.structure);
    if (g.bead_width) lines.push("bead width: " + fmt(g.bead_width) + " mm");
    var mg = margin(g);
    if (mg !== null) lines.push("clearance margin: " + fmt(mg) + " mm");
    if (g.lift) lines.push("lifted");
    Object.keys(g.metrics || {}).sort().forEach(function (k) { lines.push(k + ": " + fmt(g.metrics[k])); });
    return lines;
  }
  function describeMove(k) {
    var g = G[GROUP[k]], lines = ["move " + k + " (" + KIND_NAMES[KIND[k]] + ")"];
    if (D.texts_gzip) lines.push("line " + REF[k] + ": " + (TEXTS ? TEXTS[k] : "…"));
    else if (REF[k] >= 0) lines.push("element " + REF[k] + " of " + (g.kind === "travel" ? "the travel" : "leg " + g.leg));
    var layer = L[LAYER[k]];
    if (layer && L.length > 1) lines.push(layer.label + (layer.z !== null && layer.z !== undefined ? ", z " + fmt(layer.z) + " mm" : ""));
    return lines;
  }
  function showTip(sx, sy, lines) {
    tip.textContent = "";
    lines.forEach(function (t, i) { var d = document.createElement("div"); d.textContent = t; if (i === 0) d.className = "head"; tip.appendChild(d); });
    tip.style.display = "block";
    var r = tip.getBoundingClientRect(), box = canvas.getBoundingClientRect();
    tip.style.left = Math.min(box.left + sx + 14, window.innerWidth - r.width - 4) + "px";
    tip.style.top = Math.min(box.top + sy + 14, window.innerHeight - r.height - 4) + "px";
  }

  // ------------------------------------------------------------------ events
  var drag = null, raf = 0;
  function redraw() { if (!raf) raf = requestAnimationFrame(function () { raf = 0; draw(); }); }
  function local(ev) { var b = canvas.getBoundingClientRect(); return [ev.clientX - b.left, ev.clientY - b.top]; }
  canvas.addEventListener("wheel", function (ev) {
    ev.preventDefault();
    var p = local(ev), f = Math.exp(-ev.deltaY * 0.0015);
    zoomAt(p[0], p[1], f);
  }, { passive: false });
  function zoomAt(sx, sy, f) {
    state.tx = sx - f * (sx - state.tx); state.ty = sy - f * (sy - state.ty); state.scale *= f;
    redraw();
  }
  canvas.addEventListener("mousedown", function (ev) { var p = local(ev); drag = { x: p[0], y: p[1], tx: state.tx, ty: state.ty, moved: false }; });
  window.addEventListener("mouseup", function (ev) {
    if (drag && !drag.moved && ev.target === canvas) {
      var p = local(ev), k = pick(p[0], p[1]);
      state.selected = k;
      info.textContent = "";
      if (k >= 0) describeMove(k).concat(describeGroup(G[GROUP[k]])).forEach(function (t) { var d = document.createElement("div"); d.textContent = t; info.appendChild(d); });
      else info.textContent = "click a move to see its program line or element";
      redraw();
    }
    drag = null;
  });
  canvas.addEventListener("mousemove", function (ev) {
    var p = local(ev);
    if (drag) {
      if (Math.abs(p[0] - drag.x) + Math.abs(p[1] - drag.y) > 3) drag.moved = true;
      state.tx = drag.tx + p[0] - drag.x; state.ty = drag.ty + p[1] - drag.y; tip.style.display = "none"; redraw();
      return;
    }
    var k = pick(p[0], p[1]);
    if (k !== state.hover) { state.hover = k; redraw(); }
    if (k >= 0) showTip(p[0], p[1], describeGroup(G[GROUP[k]]).concat([""]).concat(describeMove(k)));
    else {
      var o = pickObstacle(p[0], p[1]);
      if (o) showTip(p[0], p[1], ["obstacle " + o[1], o[0] + " " + o[2] + " of the scene"]);
      else tip.style.display = "none";
    }
  });
  canvas.addEventListener("mouseleave", function () { tip.style.display = "none"; if (state.hover >= 0) { state.hover = -1; redraw(); } });
  canvas.addEventListener("dblclick", function () { fit(); redraw(); });
  $("fit").addEventListener("click", function () { fit(); redraw(); });
  $("zoomin").addEventListener("click", function () { zoomAt(W / 2, H / 2, 1.5); });
  $("zoomout").addEventListener("click", function () { zoomAt(W / 2, H / 2, 1 / 1.5); });
  select.addEventListener("change", function () { state.colour = select.value; buildPaths(); redraw(); });
  ["zones", "ids"].forEach(function (id) { $(id).addEventListener("change", redraw); });
  $("bead").addEventListener("change", function () { drawLegend(state.colour); redraw(); });
  $("travels").addEventListener("change", function () { buildPaths(); redraw(); });
  var slider = $("layer"), all = $("all");
  slider.max = String(Math.max(0, L.length - 1));
  if (L.length < 2) $("layers").style.display = "none";
  function setLayer() {
    state.layer = all.checked ? -1 : Number(slider.value);
    var l = L[state.layer];
    $("layerlabel").textContent = state.layer < 0 ? "all " + L.length + " layers" : l.label + (l.z !== null ? " (z " + fmt(l.z) + " mm)" : "");
    state.hover = -1; buildObstacles(); buildPaths(); if (api.ready) redraw();
  }
  slider.addEventListener("input", function () { all.checked = false; setLayer(); });
  all.addEventListener("change", setLayer);
  function resize() {
    var b = canvas.parentElement.getBoundingClientRect();
    W = Math.max(100, b.width); H = Math.max(100, b.height);
    canvas.width = Math.round(W * DPR); canvas.height = Math.round(H * DPR);
    canvas.style.width = W + "px"; canvas.style.height = H + "px";
  }
  window.addEventListener("resize", function () { resize(); redraw(); });

  // ------------------------------------------------------------------ start
  api.parseMs = performance.now() - t0;
  api.setLayer = function (k) { if (k < 0) { all.checked = true; } else { all.checked = false; slider.value = String(k); } setLayer(); };
  api.zoom = function (f) { zoomAt(W / 2, H / 2, f); };
  api.screenOf = function (x, y) { var b = canvas.getBoundingClientRect(); return [b.left + state.tx + state.scale * x, b.top + state.ty - state.scale * y]; };
  api.movePoint = function (k) { var a = START[k], b = OFF[k + 1] - 1, m = (a + b) >> 1; if (b - a === 1) return [(P[2 * a] + P[2 * b]) / 2, (P[2 * a + 1] + P[2 * b + 1]) / 2]; return [P[2 * m], P[2 * m + 1]]; };
  api.layerOf = function (k) { return LAYER[k]; };
  api.kindOf = function (k) { return KIND[k]; };
  api.movesOfLayer = function (k) { var n = 0; for (var i = 0; i < N; i++) if (LAYER[i] === k) n++; return n; };
  EXT = extent();
  buildObstacles();
  setLayer(); // sets the layer's label first: the bar's height is final when the canvas is sized
  resize();
  fit();
  draw();
  // the bar may wrap to another line when a label changes: size the canvas again
  if (typeof ResizeObserver !== "undefined") {
    new ResizeObserver(function () {
      var b = canvas.parentElement.getBoundingClientRect();
      if (Math.abs(b.width - W) > 0.5 || Math.abs(b.height - H) > 0.5) { resize(); redraw(); }
    }).observe(canvas.parentElement);
  }
  api.readyMs = performance.now() - t0;
  api.ready = true;
  api.startMs = t0;
  setTimeout(unpackTexts, 0);
})();
