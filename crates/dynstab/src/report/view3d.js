// dynstab's 3-D view of a vortex lattice (docs/geometry-view3d.md): a 2-D canvas drawing,
// orthographic projection, painter's algorithm (far primitives first), flat shading by the panel
// normal, wireframe edges. No library, no network. Defined once per page; every `.view3d`
// container is initialised from its `{id}-data` JSON block.
(function () {
  "use strict";
  if (window.dynstabView3d) {
    window.dynstabView3d.initAll();
    return;
  }
  var DEG = Math.PI / 180;
  // Surface colours (a surface and its mirror image share one) and control colours.
  var SURFACE_COLOURS = ["#8fb3d9", "#9fd19a", "#d9c08f", "#b7a6d9", "#8fd3cf", "#d9a6b9", "#c9c9a0", "#a6bfd9"];
  var CONTROL_COLOURS = ["#e15759", "#f28e2b", "#e377c2", "#bcbd22", "#17becf", "#9467bd", "#8c564b", "#d62728"];
  // Standard views: yaw ψ about the vertical (z) axis from the nose, pitch θ = viewer elevation.
  // front: from ahead (the right wing on the screen's left), z down on screen; side: from the
  // left (nose to the left), z down; top: from above, nose up, right wing right.
  var VIEWS = {
    front: [0, 0],
    side: [-90, 0],
    top: [180, 90],
    iso: [-45, 30]
  };
  // Light direction in view coordinates (right, up, toward the viewer), unit.
  var LIGHT = [-0.36, 0.48, 0.8];
  var SEG_LEG = 0, SEG_NORMAL = 1, SEG_BODY = 2;
  var SEG_STYLE = [
    { colour: "rgba(110, 80, 170, 0.45)", width: 0.7 },
    { colour: "#b01818", width: 1.0 },
    { colour: "#37474f", width: 1.0 }
  ];
  var LEG_PIECES = 6, RING_SIDES = 24, ENVELOPE_LINES = 8; // RING_SIDES a multiple of ENVELOPE_LINES
  var views = {};

  function hexRgb(hex) {
    var n = parseInt(hex.slice(1), 16);
    return [(n >> 16) & 255, (n >> 8) & 255, n & 255];
  }

  function num(x) {
    return x === null || x === undefined ? 0 : +x;
  }

  // Four significant digits, trailing zeros trimmed.
  function short(x) {
    if (!isFinite(x)) return String(x);
    return String(+x.toPrecision(4));
  }

  function sub(a, b) { return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]; }
  function dot(a, b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
  function cross(a, b) {
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  }
  function unit(a) {
    var n = Math.sqrt(dot(a, a));
    return n > 0 ? [a[0] / n, a[1] / n, a[2] / n] : [1, 0, 0];
  }

  // The scene from its JSON: typed arrays, per-panel surface/chord/controls, and the line
  // segments (legs, normals, bodies) in world coordinates.
  function decode(raw) {
    var d = { raw: raw, unit: raw.unit || "m" };
    d.points = Float64Array.from(raw.points, num);
    d.corners = Int32Array.from(raw.panels.corners);
    d.panelStrip = Int32Array.from(raw.panels.strip);
    d.cp = Float64Array.from(raw.panels.control_point, num);
    d.normal = Float64Array.from(raw.panels.normal, num);
    d.nPanels = d.panelStrip.length;
    d.surfaces = raw.surfaces;
    d.stripSurface = raw.strips.surface;
    d.stripChord = raw.strips.chord.map(num);
    d.controls = raw.controls.map(function (c) { return c.name; });
    d.panelControls = [];
    for (var i = 0; i < d.nPanels; i++) d.panelControls.push([]);
    raw.controls.forEach(function (c, k) {
      c.panels.forEach(function (p) { if (p < d.nPanels) d.panelControls[p].push(k); });
    });
    // Chordwise position within the strip (panels of a strip are contiguous, LE first).
    d.stripFirst = {};
    d.stripCount = {};
    d.chordwise = new Int32Array(d.nPanels);
    for (i = 0; i < d.nPanels; i++) {
      var s = d.panelStrip[i];
      if (!(s in d.stripFirst)) { d.stripFirst[s] = i; d.stripCount[s] = 0; }
      d.chordwise[i] = i - d.stripFirst[s];
      d.stripCount[s] += 1;
    }
    colours(d);
    bounds(d, raw);
    segments(d, raw);
    return d;
  }

  // Base colour of each panel: its surface's (a mirror image shares it), or its first
  // control's when control surfaces are shown.
  function colours(d) {
    var byName = {}, next = 0;
    d.surfaceColour = d.surfaces.map(function (name) {
      var base = name.replace(/ \(mirror\)$/, "").replace(/ \(YDUP\)$/, "");
      if (!(base in byName)) byName[base] = next++;
      return hexRgb(SURFACE_COLOURS[byName[base] % SURFACE_COLOURS.length]);
    });
    d.surfaceLegend = Object.keys(byName).map(function (name) {
      return [name, SURFACE_COLOURS[byName[name] % SURFACE_COLOURS.length]];
    });
    d.controlColour = d.controls.map(function (_, k) {
      return hexRgb(CONTROL_COLOURS[k % CONTROL_COLOURS.length]);
    });
  }

  // Bounding box of panels and bodies: the orbit centre and the radius the reset view fits.
  function bounds(d, raw) {
    var lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    function add(x, y, z, r) {
      var p = [x, y, z];
      for (var k = 0; k < 3; k++) {
        lo[k] = Math.min(lo[k], p[k] - r);
        hi[k] = Math.max(hi[k], p[k] + r);
      }
    }
    for (var i = 0; i < d.corners.length; i++) {
      var c = 3 * d.corners[i];
      add(d.points[c], d.points[c + 1], d.points[c + 2], 0);
    }
    raw.bodies.forEach(function (b) {
      for (var j = 0; j < b.radii.length; j++) add(num(b.nodes[3 * j]), num(b.nodes[3 * j + 1]), num(b.nodes[3 * j + 2]), num(b.radii[j]));
    });
    if (!isFinite(lo[0])) { lo = [-1, -1, -1]; hi = [1, 1, 1]; }
    d.centre = [(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2];
    d.radius = Math.max(1e-9, 0.5 * Math.sqrt(dot(sub(hi, lo), sub(hi, lo))));
  }

  // World line segments: x1 y1 z1 x2 y2 z2 per segment, with a style code.
  function segments(d, raw) {
    var xyz = [], style = [];
    function seg(a, b, s) { xyz.push(a[0], a[1], a[2], b[0], b[1], b[2]); style.push(s); }
    // Trailing legs: straight aft (−x) to the plane x = leg_end_x, split in pieces so that the
    // depth sort places them sensibly against the panels.
    var xEnd = num(raw.leg_end_x);
    raw.legs.forEach(function (p) {
      var a = [d.points[3 * p], d.points[3 * p + 1], d.points[3 * p + 2]];
      if (!(xEnd < a[0])) return;
      for (var k = 0; k < LEG_PIECES; k++) {
        var x0 = a[0] + (xEnd - a[0]) * k / LEG_PIECES, x1 = a[0] + (xEnd - a[0]) * (k + 1) / LEG_PIECES;
        seg([x0, a[1], a[2]], [x1, a[1], a[2]], SEG_LEG);
      }
    });
    // Normals from the control point, a quarter of the strip's chord divided by its panels long.
    for (var i = 0; i < d.nPanels; i++) {
      var s = d.panelStrip[i];
      var len = 0.25 * (d.stripChord[s] || d.radius * 0.05) / Math.max(1, Math.sqrt(d.stripCount[s]));
      var c = [d.cp[3 * i], d.cp[3 * i + 1], d.cp[3 * i + 2]];
      var n = [d.normal[3 * i], d.normal[3 * i + 1], d.normal[3 * i + 2]];
      seg(c, [c[0] + len * n[0], c[1] + len * n[1], c[2] + len * n[2]], SEG_NORMAL);
    }
    // Bodies: a ring at every node (in the plane normal to the local axis) and lines along the
    // envelope.
    raw.bodies.forEach(function (b) {
      var m = b.radii.length, rings = [];
      for (var j = 0; j < m; j++) {
        var p = [num(b.nodes[3 * j]), num(b.nodes[3 * j + 1]), num(b.nodes[3 * j + 2])];
        var lo = Math.max(0, j - 1), hi = Math.min(m - 1, j + 1);
        var axis = unit(sub([num(b.nodes[3 * hi]), num(b.nodes[3 * hi + 1]), num(b.nodes[3 * hi + 2])],
          [num(b.nodes[3 * lo]), num(b.nodes[3 * lo + 1]), num(b.nodes[3 * lo + 2])]));
        var e1 = unit(cross(axis, Math.abs(axis[2]) < 0.9 ? [0, 0, 1] : [0, 1, 0]));
        var e2 = cross(axis, e1), r = num(b.radii[j]), ring = [];
        for (var k = 0; k < RING_SIDES; k++) {
          var t = 2 * Math.PI * k / RING_SIDES, ct = Math.cos(t) * r, st = Math.sin(t) * r;
          ring.push([p[0] + ct * e1[0] + st * e2[0], p[1] + ct * e1[1] + st * e2[1], p[2] + ct * e1[2] + st * e2[2]]);
        }
        if (r > 0) for (k = 0; k < RING_SIDES; k++) seg(ring[k], ring[(k + 1) % RING_SIDES], SEG_BODY);
        rings.push(ring);
      }
      for (j = 0; j + 1 < m; j++) {
        for (var e = 0; e < ENVELOPE_LINES; e++) {
          var k2 = Math.round(e * RING_SIDES / ENVELOPE_LINES);
          seg(rings[j][k2], rings[j + 1][k2], SEG_BODY);
        }
      }
      for (j = 0; j + 1 < m; j++) seg([num(b.nodes[3 * j]), num(b.nodes[3 * j + 1]), num(b.nodes[3 * j + 2])],
        [num(b.nodes[3 * j + 3]), num(b.nodes[3 * j + 4]), num(b.nodes[3 * j + 5])], SEG_BODY);
    });
    d.segXyz = Float64Array.from(xyz);
    d.segStyle = Uint8Array.from(style);
  }

  // The camera basis: screen right r, screen up u, view direction f (into the screen).
  function basis(yaw, pitch) {
    var cy = Math.cos(yaw * DEG), sy = Math.sin(yaw * DEG), cp = Math.cos(pitch * DEG), sp = Math.sin(pitch * DEG);
    var e = [cp * cy, cp * sy, -sp]; // from the target toward the viewer (z down: above is −z)
    var f = [-e[0], -e[1], -e[2]];
    var r = [sy, -cy, 0];
    var u = cross(r, f);
    return { r: r, u: u, f: f };
  }

  function View(root) {
    this.root = root;
    this.id = root.id;
    var block = document.getElementById(root.id + "-data");
    this.d = decode(JSON.parse(block.textContent));
    this.canvas = root.querySelector("canvas");
    this.ctx = this.canvas.getContext("2d");
    this.pickBox = root.querySelector(".view3d-pick");
    this.show = { panels: true, normals: false, controls: true, bodies: true, legs: true };
    this.renders = 0;
    this.picked = -1;
    this.pending = false;
    var self = this;
    root.querySelectorAll("input[data-show]").forEach(function (box) {
      self.show[box.dataset.show] = box.checked;
      box.addEventListener("change", function () {
        self.show[box.dataset.show] = box.checked;
        self.request();
      });
    });
    root.querySelectorAll("button[data-view]").forEach(function (button) {
      button.addEventListener("click", function () { self.setView(button.dataset.view); });
    });
    this.legend();
    this.bind();
    this.reset();
    if (window.ResizeObserver) new ResizeObserver(function () { self.request(); }).observe(this.canvas);
    window.addEventListener("beforeprint", function () { self.render(); });
    this.render();
  }

  View.prototype.legend = function () {
    var d = this.d, html = "";
    function esc(t) { return String(t).replace(/[&<>"]/g, function (c) { return { "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;" }[c]; }); }
    d.surfaceLegend.forEach(function (s) {
      html += '<span class="view3d-swatch" style="background:' + s[1] + '"></span>' + esc(s[0]);
    });
    d.controls.forEach(function (name, k) {
      html += '<span class="view3d-swatch" style="background:' + CONTROL_COLOURS[k % CONTROL_COLOURS.length] + '"></span>' + esc(name);
    });
    var marks = " · ref. point ⊕" + (d.raw.cg ? " · CG ◐" : "") + " · lengths in " + esc(d.unit) +
      " · trailing legs drawn to x = " + short(num(d.raw.leg_end_x)) + " " + esc(d.unit) + " (the model's go to infinity)";
    this.root.querySelector(".view3d-legend").innerHTML = html + marks;
  };

  View.prototype.reset = function () {
    this.yaw = VIEWS.iso[0];
    this.pitch = VIEWS.iso[1];
    this.zoom = 1;
    this.panX = 0;
    this.panY = 0;
    this.request();
  };

  View.prototype.setView = function (name) {
    if (name === "reset") return this.reset();
    var v = VIEWS[name];
    if (!v) return;
    this.yaw = v[0];
    this.pitch = v[1];
    this.request();
  };

  // Pixels per length unit at the current zoom (the reset view fits the bounding sphere).
  View.prototype.scale = function () {
    var w = this.canvas.clientWidth || 1, h = this.canvas.clientHeight || 1;
    return this.zoom * 0.46 * Math.min(w, h) / this.d.radius;
  };

  View.prototype.origin = function () {
    return [(this.canvas.clientWidth || 1) / 2 + this.panX, (this.canvas.clientHeight || 1) / 2 + this.panY];
  };

  // Canvas coordinates (CSS px) and depth of a world point.
  View.prototype.toScreen = function (p, cam, s, o) {
    var q = sub(p, this.d.centre);
    return [o[0] + s * dot(cam.r, q), o[1] - s * dot(cam.u, q), dot(cam.f, q)];
  };

  View.prototype.request = function () {
    this.root.dataset.yaw = String(Math.round(this.yaw * 1000) / 1000);
    this.root.dataset.pitch = String(Math.round(this.pitch * 1000) / 1000);
    this.root.dataset.zoom = String(Math.round(this.zoom * 1e6) / 1e6);
    if (this.pending) return;
    this.pending = true;
    var self = this;
    requestAnimationFrame(function () { self.pending = false; self.render(); });
  };

  View.prototype.render = function () {
    var canvas = this.canvas, ctx = this.ctx, d = this.d;
    var w = canvas.clientWidth || 300, h = canvas.clientHeight || 150, dpr = window.devicePixelRatio || 1;
    if (canvas.width !== Math.round(w * dpr) || canvas.height !== Math.round(h * dpr)) {
      canvas.width = Math.round(w * dpr);
      canvas.height = Math.round(h * dpr);
    }
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.fillStyle = "#ffffff";
    ctx.fillRect(0, 0, w, h);
    var cam = basis(this.yaw, this.pitch), s = this.scale(), o = this.origin();
    this.cam = cam;
    // Every vertex projected once.
    var np = d.points.length / 3, sx = new Float64Array(np), sy = new Float64Array(np), sz = new Float64Array(np);
    var c = d.centre, i, k;
    for (i = 0; i < np; i++) {
      var qx = d.points[3 * i] - c[0], qy = d.points[3 * i + 1] - c[1], qz = d.points[3 * i + 2] - c[2];
      sx[i] = o[0] + s * (cam.r[0] * qx + cam.r[1] * qy + cam.r[2] * qz);
      sy[i] = o[1] - s * (cam.u[0] * qx + cam.u[1] * qy + cam.u[2] * qz);
      sz[i] = cam.f[0] * qx + cam.f[1] * qy + cam.f[2] * qz;
    }
    this.sx = sx; this.sy = sy; this.sz = sz;
    // Primitives: panels (0 … nPanels − 1) then segments; depth of each = mean depth.
    var nSeg = d.segStyle.length, order = [], depth = new Float64Array(d.nPanels + nSeg);
    this.visible = new Uint8Array(d.nPanels);
    for (i = 0; i < d.nPanels; i++) {
      var controlled = d.panelControls[i].length > 0;
      if (!(controlled && this.show.controls) && !this.show.panels) continue;
      this.visible[i] = 1;
      var zsum = 0;
      for (k = 0; k < 4; k++) zsum += sz[d.corners[4 * i + k]];
      depth[i] = zsum / 4;
      order.push(i);
    }
    var segShown = [this.show.legs, this.show.normals, this.show.bodies];
    for (i = 0; i < nSeg; i++) {
      if (!segShown[d.segStyle[i]]) continue;
      var b = 6 * i;
      depth[d.nPanels + i] = 0.5 * (cam.f[0] * (d.segXyz[b] + d.segXyz[b + 3] - 2 * c[0]) +
        cam.f[1] * (d.segXyz[b + 1] + d.segXyz[b + 4] - 2 * c[1]) + cam.f[2] * (d.segXyz[b + 2] + d.segXyz[b + 5] - 2 * c[2]));
      order.push(d.nPanels + i);
    }
    // Painter's algorithm: the farthest first.
    order.sort(function (a, b) { return depth[b] - depth[a]; });
    ctx.lineJoin = "round";
    for (var j = 0; j < order.length; j++) {
      var id = order[j];
      if (id < d.nPanels) this.drawPanel(id, cam);
      else this.drawSegment(id - d.nPanels, cam, s, o);
    }
    this.drawMarks(cam, s, o);
    this.drawTriad(cam, h);
    this.renders += 1;
    this.root.dataset.renders = String(this.renders);
  };

  View.prototype.drawPanel = function (i, cam) {
    var d = this.d, ctx = this.ctx, sx = this.sx, sy = this.sy;
    var n = [d.normal[3 * i], d.normal[3 * i + 1], d.normal[3 * i + 2]];
    // Two-sided flat shading (a thin surface is lit alike from either side).
    var nv = [dot(cam.r, n), dot(cam.u, n), -dot(cam.f, n)];
    var shade = 0.5 + 0.5 * Math.abs(nv[0] * LIGHT[0] + nv[1] * LIGHT[1] + nv[2] * LIGHT[2]);
    var controls = d.panelControls[i];
    var base = controls.length > 0 && this.show.controls ? d.controlColour[controls[0]] : d.surfaceColour[d.stripSurface[d.panelStrip[i]]] || [180, 180, 180];
    if (i === this.picked) base = [255, 215, 0];
    ctx.beginPath();
    for (var k = 0; k < 4; k++) {
      var p = d.corners[4 * i + k];
      if (k === 0) ctx.moveTo(sx[p], sy[p]); else ctx.lineTo(sx[p], sy[p]);
    }
    ctx.closePath();
    ctx.fillStyle = "rgb(" + Math.round(base[0] * shade) + "," + Math.round(base[1] * shade) + "," + Math.round(base[2] * shade) + ")";
    ctx.fill();
    ctx.strokeStyle = "rgba(20, 30, 40, 0.55)";
    ctx.lineWidth = 0.6;
    ctx.stroke();
  };

  View.prototype.drawSegment = function (i, cam, s, o) {
    var d = this.d, ctx = this.ctx, b = 6 * i, st = SEG_STYLE[d.segStyle[i]];
    var a = this.toScreen([d.segXyz[b], d.segXyz[b + 1], d.segXyz[b + 2]], cam, s, o);
    var e = this.toScreen([d.segXyz[b + 3], d.segXyz[b + 4], d.segXyz[b + 5]], cam, s, o);
    ctx.beginPath();
    ctx.moveTo(a[0], a[1]);
    ctx.lineTo(e[0], e[1]);
    ctx.strokeStyle = st.colour;
    ctx.lineWidth = st.width;
    ctx.stroke();
  };

  // The CG (the quartered disc) and the reference point (a circled cross, drawn last so that it
  // shows when the two coincide), on top of everything.
  View.prototype.drawMarks = function (cam, s, o) {
    var ctx = this.ctx, raw = this.d.raw;
    ctx.strokeStyle = "#000";
    ctx.lineWidth = 1.2;
    ctx.font = "11px sans-serif";
    if (raw.cg) {
      var g = this.toScreen(raw.cg.map(num), cam, s, o);
      ctx.beginPath(); ctx.arc(g[0], g[1], 7, 0, 2 * Math.PI); ctx.fillStyle = "#fff"; ctx.fill(); ctx.stroke();
      ctx.fillStyle = "#000";
      ctx.beginPath(); ctx.moveTo(g[0], g[1]); ctx.arc(g[0], g[1], 7, -Math.PI / 2, 0); ctx.closePath(); ctx.fill();
      ctx.beginPath(); ctx.moveTo(g[0], g[1]); ctx.arc(g[0], g[1], 7, Math.PI / 2, Math.PI); ctx.closePath(); ctx.fill();
      ctx.fillText("CG", g[0] + 9, g[1] + 12);
    }
    var ref = this.toScreen((raw.reference_point || [0, 0, 0]).map(num), cam, s, o);
    ctx.beginPath();
    ctx.arc(ref[0], ref[1], 6, 0, 2 * Math.PI);
    ctx.moveTo(ref[0] - 9, ref[1]); ctx.lineTo(ref[0] + 9, ref[1]);
    ctx.moveTo(ref[0], ref[1] - 9); ctx.lineTo(ref[0], ref[1] + 9);
    ctx.stroke();
    ctx.fillStyle = "#000";
    ctx.fillText("ref", ref[0] + 9, ref[1] - 6);
  };

  // Body axes x (forward), y (right), z (down) in the lower left corner.
  View.prototype.drawTriad = function (cam, h) {
    var ctx = this.ctx, o = [42, h - 42], L = 28;
    var axes = [["x", [1, 0, 0], "#c62828"], ["y", [0, 1, 0], "#2e7d32"], ["z", [0, 0, 1], "#1565c0"]];
    ctx.font = "bold 12px sans-serif";
    axes.forEach(function (a) {
      var ex = dot(cam.r, a[1]), ey = -dot(cam.u, a[1]);
      ctx.beginPath();
      ctx.moveTo(o[0], o[1]);
      ctx.lineTo(o[0] + L * ex, o[1] + L * ey);
      ctx.strokeStyle = a[2];
      ctx.lineWidth = 2;
      ctx.stroke();
      ctx.fillStyle = a[2];
      ctx.fillText(a[0], o[0] + (L + 8) * ex - 4, o[1] + (L + 8) * ey + 4);
    });
  };

  // The front-most visible panel whose projected outline contains the canvas point (x, y), or −1.
  View.prototype.pickAt = function (x, y) {
    var d = this.d, best = -1, bestDepth = Infinity;
    if (!this.sx) return -1;
    for (var i = 0; i < d.nPanels; i++) {
      if (!this.visible[i]) continue;
      var inside = false, zsum = 0;
      for (var k = 0, m = 3; k < 4; m = k++) {
        var a = d.corners[4 * i + k], b = d.corners[4 * i + m];
        var ax = this.sx[a], ay = this.sy[a], bx = this.sx[b], by = this.sy[b];
        if ((ay > y) !== (by > y) && x < (bx - ax) * (y - ay) / (by - ay) + ax) inside = !inside;
        zsum += this.sz[a];
      }
      if (inside && zsum / 4 < bestDepth) { best = i; bestDepth = zsum / 4; }
    }
    return best;
  };

  View.prototype.pick = function (x, y) {
    var i = this.pickAt(x, y), d = this.d;
    this.picked = i;
    this.root.dataset.picked = i >= 0 ? String(i) : "";
    if (i < 0) {
      this.pickBox.textContent = "No panel there.";
    } else {
      var s = d.panelStrip[i], names = d.panelControls[i].map(function (k) { return d.controls[k]; });
      var surface = d.surfaces[d.stripSurface[s]];
      this.pickBox.textContent = "surface " + surface + ", strip " + (s + 1) + ", panel " + (i + 1) +
        " (chordwise " + (d.chordwise[i] + 1) + " of " + d.stripCount[s] + "), chord " + short(d.stripChord[s]) +
        " " + d.unit + ", controls: " + (names.length ? names.join(", ") : "none") +
        "; control point (" + [0, 1, 2].map(function (k) { return short(d.cp[3 * i + k]); }).join(", ") + ") " + d.unit;
      this.root.dataset.pickedSurface = surface;
    }
    this.request();
    return i;
  };

  View.prototype.bind = function () {
    var self = this, canvas = this.canvas, drag = null;
    canvas.addEventListener("contextmenu", function (e) { e.preventDefault(); });
    canvas.addEventListener("pointerdown", function (e) {
      drag = { x: e.clientX, y: e.clientY, x0: e.clientX, y0: e.clientY, pan: e.button === 2 || e.button === 1 || e.shiftKey, button: e.button };
      canvas.setPointerCapture(e.pointerId);
      canvas.classList.add("view3d-dragging");
      e.preventDefault();
    });
    canvas.addEventListener("pointermove", function (e) {
      if (!drag) return;
      var dx = e.clientX - drag.x, dy = e.clientY - drag.y;
      drag.x = e.clientX; drag.y = e.clientY;
      if (drag.pan) {
        self.panX += dx; self.panY += dy;
      } else {
        // The lattice turns with the pointer (its near side follows the drag): a drag to the
        // right moves the viewer to its left, round the vertical axis.
        self.yaw = ((self.yaw + 0.4 * dx + 540) % 360) - 180;
        self.pitch = Math.max(-90, Math.min(90, self.pitch + 0.4 * dy));
      }
      self.request();
    });
    canvas.addEventListener("pointerup", function (e) {
      if (!drag) return;
      var moved = Math.abs(e.clientX - drag.x0) + Math.abs(e.clientY - drag.y0);
      var click = moved < 4 && drag.button === 0 && !drag.pan;
      drag = null;
      canvas.classList.remove("view3d-dragging");
      if (click) {
        var box = canvas.getBoundingClientRect();
        self.pick(e.clientX - box.left, e.clientY - box.top);
      }
    });
    canvas.addEventListener("dblclick", function () { self.reset(); });
    canvas.addEventListener("wheel", function (e) {
      e.preventDefault();
      // Zoom about the cursor: the world point under it stays there.
      var box = canvas.getBoundingClientRect(), m = [e.clientX - box.left, e.clientY - box.top];
      var factor = Math.exp(-0.0015 * Math.max(-500, Math.min(500, e.deltaY)));
      var next = Math.max(0.02, Math.min(500, self.zoom * factor)), ratio = next / self.zoom;
      var o = self.origin();
      var o2 = [m[0] - (m[0] - o[0]) * ratio, m[1] - (m[1] - o[1]) * ratio];
      self.panX += o2[0] - o[0];
      self.panY += o2[1] - o[1];
      self.zoom = next;
      self.request();
    }, { passive: false });
  };

  function initAll() {
    document.querySelectorAll(".view3d").forEach(function (root) {
      if (!root.id || views[root.id] || !document.getElementById(root.id + "-data")) return;
      try {
        views[root.id] = new View(root);
        root.dataset.ready = "1";
      } catch (err) {
        root.dataset.error = String(err);
        throw err;
      }
    });
  }

  window.dynstabView3d = {
    initAll: initAll,
    views: views,
    // Viewport (client) coordinates, CSS px, of the body-axes point p in view `id`.
    project: function (id, p) {
      var v = views[id], box = v.canvas.getBoundingClientRect();
      var q = v.toScreen(p, basis(v.yaw, v.pitch), v.scale(), v.origin());
      return [box.left + q[0], box.top + q[1]];
    },
    // Centre (mean of the corners) of panel i, body axes.
    panelCentre: function (id, i) {
      var d = views[id].d, c = [0, 0, 0];
      for (var k = 0; k < 4; k++) for (var j = 0; j < 3; j++) c[j] += d.points[3 * d.corners[4 * i + k] + j] / 4;
      return c;
    },
    setView: function (id, name) { views[id].setView(name); },
    render: function (id) { views[id].render(); }
  };
  initAll();
  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", initAll);
})();
