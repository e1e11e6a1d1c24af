// dynstab report: the mode-shape animations (docs/report.md, "Mode shapes"). Reads
// script#dynstab-mode-shapes (report::mode_shapes::ModeShapes) and draws, per
// div.mode-shape, the outline moved by the frame's attitude and offsets in an oblique
// orthographic view. Body axes x forward, y right, z down; earth axes north, east, down.
// The frame drawn is the data's frame k (no interpolation); its index and time are the
// container's data-frame and data-time, data-playing says whether it plays.
(function () {
  "use strict";
  var block = document.getElementById("dynstab-mode-shapes");
  if (!block) { return; }
  var data = JSON.parse(block.textContent);
  var segments = data.outline.segments;
  var theta0 = data.reference.theta0_rad;
  var reduced = window.matchMedia && window.matchMedia("(prefers-reduced-motion: reduce)").matches;
  var anims = [];

  // Body-to-earth matrix of the 3-2-1 Euler angles (psi, theta, phi).
  function dcm(phi, th, psi) {
    var cf = Math.cos(phi), sf = Math.sin(phi), ct = Math.cos(th), st = Math.sin(th);
    var cp = Math.cos(psi), sp = Math.sin(psi);
    return [[ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp],
            [ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp],
            [-st, sf * ct, cf * ct]];
  }
  function apply(m, p, o) {
    return [m[0][0] * p[0] + m[0][1] * p[1] + m[0][2] * p[2] + o[0],
            m[1][0] * p[0] + m[1][1] * p[1] + m[1][2] * p[2] + o[1],
            m[2][0] * p[0] + m[2][1] * p[1] + m[2][2] * p[2] + o[2]];
  }
  // Screen axes of a camera at azimuth A (from north toward east) and elevation E.
  function camera(view) {
    var a = view.azimuth_deg * Math.PI / 180, e = view.elevation_deg * Math.PI / 180;
    var d = [Math.cos(e) * Math.cos(a), Math.cos(e) * Math.sin(a), -Math.sin(e)];
    var f = [-d[0], -d[1], -d[2]], up = [0, 0, -1];
    var r = [f[1] * up[2] - f[2] * up[1], f[2] * up[0] - f[0] * up[2], f[0] * up[1] - f[1] * up[0]];
    var n = Math.hypot(r[0], r[1], r[2]) || 1;
    r = [r[0] / n, r[1] / n, r[2] / n];
    var u = [r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2], r[0] * f[1] - r[1] * f[0]];
    return { right: r, up: u };
  }
  function project(cam, p) {
    return [p[0] * cam.right[0] + p[1] * cam.right[1] + p[2] * cam.right[2],
            p[0] * cam.up[0] + p[1] * cam.up[1] + p[2] * cam.up[2]];
  }
  function niceLength(x) {
    var p = Math.pow(10, Math.floor(Math.log10(x)));
    var m = x / p;
    return (m >= 5 ? 5 : m >= 2 ? 2 : 1) * p;
  }

  function Anim(el, shape) {
    this.el = el;
    this.shape = shape;
    this.canvas = el.querySelector("canvas");
    this.ctx = this.canvas.getContext("2d");
    this.cam = camera(shape.view);
    this.n = shape.time_s.length;
    this.dt = this.n > 1 ? shape.time_s[1] - shape.time_s[0] : 1;
    this.window = shape.time_s[this.n - 1];
    this.t = 0;
    this.frame = -1;
    this.scale = shape.default_time_scale;
    this.playing = false;
    this.translate = false;
    this.playButton = el.querySelector(".mode-play");
    this.scaleSelect = el.querySelector(".mode-scale");
    this.translateBox = el.querySelector(".mode-translate");
    this.scrub = el.querySelector(".mode-scrub");
    this.tLabel = el.querySelector(".mode-t");
    this.kLabel = el.querySelector(".mode-k");
    var self = this;
    data.time_scales.forEach(function (s) {
      var o = document.createElement("option");
      o.value = String(s);
      o.textContent = "\u00d7" + s + (s === 1 ? " (real time)" : s < 1 ? " (slow motion)" : "");
      if (s === self.scale) { o.selected = true; }
      self.scaleSelect.appendChild(o);
    });
    this.scaleSelect.addEventListener("change", function () { self.scale = Number(self.scaleSelect.value); });
    this.playButton.addEventListener("click", function () { self.setPlaying(!self.playing); });
    this.scrub.max = String(this.n - 1);
    this.scrub.addEventListener("input", function () {
      self.setPlaying(false);
      self.t = Number(self.scrub.value) * self.dt;
      self.show(Number(self.scrub.value));
    });
    // Translation is on where the offsets stay within a few aircraft sizes (a slow real
    // root's offsets would shrink the aircraft to a dot); the box toggles it.
    this.hasPosition = !!shape.position_m;
    this.translateBox.disabled = !this.hasPosition;
    this.translate = this.hasPosition && this.offsetsFit();
    this.translateBox.checked = this.translate;
    this.translateBox.addEventListener("change", function () {
      self.translate = self.translateBox.checked;
      self.fit();
      self.draw(self.frame < 0 ? 0 : self.frame);
    });
    this.fit();
  }
  Anim.prototype.offsetsFit = function () {
    var size = 0, reach = 0, k, i;
    for (i = 0; i < segments.length; i++) {
      size = Math.max(size, Math.hypot(segments[i][0], segments[i][1], segments[i][2]),
        Math.hypot(segments[i][3], segments[i][4], segments[i][5]));
    }
    for (k = 0; k < this.n; k++) {
      var p = this.shape.position_m[k];
      reach = Math.max(reach, Math.hypot(p[0], p[1], p[2]));
    }
    // An oscillation's offsets (a phugoid's climb and fall) are the point of the picture:
    // shown up to 20 aircraft sizes; a real root's only up to 4.
    return reach <= (this.shape.eigenvalue[1] !== 0 ? 20 : 4) * size;
  };
  Anim.prototype.pose = function (k) {
    var a = this.shape.attitude_rad[k];
    var o = this.translate ? this.shape.position_m[k] : [0, 0, 0];
    return { m: dcm(a[0], theta0 + a[1], a[2]), o: o };
  };
  // One scale and centre for the whole window, so the picture does not breathe.
  Anim.prototype.fit = function () {
    var lo = [Infinity, Infinity], hi = [-Infinity, -Infinity], k, i, j;
    for (k = -1; k < this.n; k++) {
      var pose = k < 0 ? { m: dcm(0, theta0, 0), o: [0, 0, 0] } : this.pose(k);
      for (i = 0; i < segments.length; i++) {
        var s = segments[i];
        var ends = [[s[0], s[1], s[2]], [s[3], s[4], s[5]]];
        for (j = 0; j < 2; j++) {
          var q = project(this.cam, apply(pose.m, ends[j], pose.o));
          lo[0] = Math.min(lo[0], q[0]); lo[1] = Math.min(lo[1], q[1]);
          hi[0] = Math.max(hi[0], q[0]); hi[1] = Math.max(hi[1], q[1]);
        }
      }
    }
    var w = this.canvas.width, h = this.canvas.height, margin = 24;
    var sx = (w - 2 * margin) / Math.max(hi[0] - lo[0], 1e-9);
    var sy = (h - 2 * margin - 28) / Math.max(hi[1] - lo[1], 1e-9);
    this.px = Math.min(sx, sy);
    this.cx = 0.5 * (lo[0] + hi[0]);
    this.cy = 0.5 * (lo[1] + hi[1]);
  };
  Anim.prototype.toCanvas = function (q) {
    return [0.5 * this.canvas.width + (q[0] - this.cx) * this.px,
            0.5 * (this.canvas.height + 28) - (q[1] - this.cy) * this.px];
  };
  Anim.prototype.strokeOutline = function (pose, colour, width) {
    var c = this.ctx, i;
    c.strokeStyle = colour;
    c.lineWidth = width;
    c.beginPath();
    for (i = 0; i < segments.length; i++) {
      var s = segments[i];
      var a = this.toCanvas(project(this.cam, apply(pose.m, [s[0], s[1], s[2]], pose.o)));
      var b = this.toCanvas(project(this.cam, apply(pose.m, [s[3], s[4], s[5]], pose.o)));
      c.moveTo(a[0], a[1]);
      c.lineTo(b[0], b[1]);
    }
    c.stroke();
  };
  Anim.prototype.draw = function (k) {
    var c = this.ctx, w = this.canvas.width, h = this.canvas.height, i;
    c.fillStyle = "#ffffff";
    c.fillRect(0, 0, w, h);
    // The undisturbed aircraft (trim attitude, on the trimmed path).
    this.strokeOutline({ m: dcm(0, theta0, 0), o: [0, 0, 0] }, "#c8c8c8", 1);
    if (this.translate) {
      c.strokeStyle = "#9ecae1";
      c.lineWidth = 1.5;
      c.beginPath();
      for (i = 0; i < this.n; i++) {
        var q = this.toCanvas(project(this.cam, this.shape.position_m[i]));
        if (i === 0) { c.moveTo(q[0], q[1]); } else { c.lineTo(q[0], q[1]); }
      }
      c.stroke();
    }
    this.strokeOutline(this.pose(k), "#1f3b73", 1.6);
    var bar = niceLength(90 / this.px);
    c.fillStyle = "#333333";
    c.strokeStyle = "#333333";
    c.lineWidth = 2;
    c.beginPath();
    c.moveTo(12, h - 12);
    c.lineTo(12 + bar * this.px, h - 12);
    c.stroke();
    c.font = "12px sans-serif";
    c.fillText(Number(bar.toPrecision(1)) + " m", 16 + bar * this.px, h - 8);
    var t = this.shape.time_s[k];
    c.fillText(this.shape.mode.replace(/_/g, " ") + "   t = " + t.toFixed(2) + " s   frame " +
      (k + 1) + "/" + this.n + (this.translate ? "" : "   (rotation only)"), 12, 18);
    c.fillText(this.readout(k), 12, 34);
  };
  // The frame's speed, height and sideways offsets and attitude, in words.
  Anim.prototype.readout = function (k) {
    var s = this.shape, a = s.attitude_rad[k], deg = 180 / Math.PI, parts = [];
    var iu = s.states.indexOf("u/V0");
    if (iu >= 0) { parts.push("\u0394u = " + (100 * s.displacement[iu][k]).toFixed(1) + " % V0"); }
    if (s.axis === "longitudinal") {
      parts.push("\u0394\u03b8 = " + (a[1] * deg).toFixed(1) + "\u00b0");
      if (s.position_m) { parts.push("\u0394h = " + (-s.position_m[k][2]).toFixed(2) + " m"); }
    } else {
      parts.push("\u0394\u03c6 = " + (a[0] * deg).toFixed(1) + "\u00b0",
        "\u0394\u03c8 = " + (a[2] * deg).toFixed(1) + "\u00b0");
      if (s.position_m) { parts.push("\u0394y = " + s.position_m[k][1].toFixed(2) + " m"); }
    }
    return parts.join("   ");
  };
  Anim.prototype.show = function (k) {
    if (k !== this.frame) {
      this.frame = k;
      this.draw(k);
    }
    var t = this.shape.time_s[k];
    this.el.setAttribute("data-frame", String(k));
    this.el.setAttribute("data-time", String(t));
    this.tLabel.textContent = "t = " + t.toFixed(2) + " s";
    this.kLabel.textContent = "frame " + (k + 1) + "/" + this.n;
    this.scrub.value = String(k);
  };
  Anim.prototype.setPlaying = function (on) {
    this.playing = on;
    this.el.setAttribute("data-playing", on ? "true" : "false");
    this.playButton.textContent = on ? "Pause" : "Play";
  };
  Anim.prototype.advance = function (seconds) {
    if (!this.playing || !(this.window > 0)) { return; }
    this.t += seconds * this.scale;
    if (this.t > this.window) { this.t = this.t % this.window; }
    this.show(Math.min(this.n - 1, Math.floor(this.t / this.dt + 1e-9)));
  };

  var containers = document.querySelectorAll("div.mode-shape");
  for (var i = 0; i < containers.length; i++) {
    var shape = data.modes[Number(containers[i].getAttribute("data-index"))];
    if (!shape) { continue; }
    var anim = new Anim(containers[i], shape);
    anim.show(0);
    anim.setPlaying(!reduced);
    anims.push(anim);
  }
  var last = null;
  function tick(now) {
    if (last !== null) {
      // A long gap (a hidden tab) is not played through.
      var seconds = Math.min((now - last) / 1000, 0.25);
      for (var j = 0; j < anims.length; j++) { anims[j].advance(seconds); }
    }
    last = now;
    window.requestAnimationFrame(tick);
  }
  window.requestAnimationFrame(tick);
  // Printing shows frame 0 (t = 0) of every animation, then the animations resume.
  var saved = [];
  window.addEventListener("beforeprint", function () {
    saved = anims.map(function (a) { return [a.playing, a.frame]; });
    anims.forEach(function (a) { a.setPlaying(false); a.show(0); });
  });
  window.addEventListener("afterprint", function () {
    anims.forEach(function (a, j) {
      if (saved[j]) { a.show(saved[j][1]); a.setPlaying(saved[j][0]); }
    });
  });
})();
