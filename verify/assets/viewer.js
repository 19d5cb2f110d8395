/* minsum-verify pages (verify/html.py inlines this file).
 *
 * Draws the JSON of #minsum-data as SVG: one trace viewer per .trace-viewer element, one picture per
 * .config-view element (each names its entry of data.views by data-view), and makes the ledger table
 * sortable and filterable.  Every number comes from the data (computed by the Python model); this
 * script only turns ticks into points.  Conventions of verify/figures.py: tick 0 at the top, ticks
 * increase clockwise, direction +1 is clockwise.
 *
 * Elements carry data attributes for tests and readers: robots data-robot and data-tick, committed
 * moves data-robot, data-target and data-direction, lane cells data-step, data-robot and data-action,
 * D* points data-state and data-value, a collision mark data-tick and data-robots, a null Look's mark
 * data-robot; a viewer's root has data-state (the state shown) and, in SSYNC and FSYNC, data-round.
 *
 * SSYNC and FSYNC traces are shown a round at a time: the stops of the controls are the states between
 * rounds, and a round's Looks are drawn as arrows from where its robots stood when they looked.
 */
(function () {
  "use strict";

  var NS = "http://www.w3.org/2000/svg";
  var DATA = JSON.parse(document.getElementById("minsum-data").textContent);
  // One colour per robot, so that a robot can be followed from step to step.
  var PALETTE = ["#1f5fa8", "#d62728", "#2ca02c", "#9467bd", "#8c564b", "#e377c2", "#17becf", "#bcbd22",
                 "#7f7f7f", "#ff7f0e"];
  var LETTER = {look: "L", move: "M", stop: "S"};

  function robotColor(i) { return PALETTE[i % PALETTE.length]; }

  function svgEl(tag, attrs, parent, text) {
    var e = document.createElementNS(NS, tag);
    setAttrs(e, attrs);
    if (text !== undefined) e.textContent = text;
    if (parent) parent.appendChild(e);
    return e;
  }

  function htmlEl(tag, attrs, parent, text) {
    var e = document.createElement(tag);
    setAttrs(e, attrs);
    if (text !== undefined) e.textContent = text;
    if (parent) parent.appendChild(e);
    return e;
  }

  function setAttrs(e, attrs) {
    for (var k in attrs) {
      if (Object.prototype.hasOwnProperty.call(attrs, k) && attrs[k] !== null && attrs[k] !== undefined) {
        e.setAttribute(k, attrs[k]);
      }
    }
  }

  // A position of the data: a number, or an exact fraction written "a/b" (verify/jsonout.py).
  function num(x) {
    if (typeof x === "number") return x;
    var s = String(x), k = s.indexOf("/");
    return k < 0 ? Number(s) : Number(s.slice(0, k)) / Number(s.slice(k + 1));
  }

  function mod(a, m) { return ((a % m) + m) % m; }

  function r2(x) { return Math.round(x * 100) / 100; }

  function niceStep(count, limit) {
    for (var step = 1; ; step *= 10) {
      var ks = [1, 2, 5];
      for (var j = 0; j < ks.length; j++) if (count / (step * ks[j]) <= limit) return step * ks[j];
    }
  }

  function fmtList(xs) { return "[" + xs.map(String).join(", ") + "]"; }

  // A value of the data in words: strings as they are (I3, not "I3"), lists in brackets, objects as key: value.
  function fmtValue(v) {
    if (v === null || v === undefined) return "";
    if (Array.isArray(v)) return "[" + v.map(fmtValue).join(", ") + "]";
    if (typeof v === "object") {
      return Object.keys(v).map(function (k) { return k + ": " + fmtValue(v[k]); }).join("; ");
    }
    return String(v);
  }

  // --- stages: the circle and the segment -------------------------------------------------------

  function CircleStage(parent, m, size) {
    var W = size, R = W / 2 - 54, cx = W / 2, cy = W / 2;
    var root = svgEl("svg", {"class": "stage circle-stage", width: W, height: W, viewBox: "0 0 " + W + " " + W,
                             role: "img", "data-ticks": m}, parent);
    this.svg = root; this.m = m; this.R = R; this.cx = cx; this.cy = cy; this.domain = "circle";
    var below = svgEl("g", {"class": "static"}, root);
    svgEl("circle", {"class": "track", cx: cx, cy: cy, r: R}, below);
    var markStep = m <= 72 ? 1 : niceStep(m, 72), labelStep = niceStep(m, 12), d = [];
    if (labelStep % markStep) labelStep = markStep * Math.max(1, Math.round(labelStep / markStep));
    for (var t = 0; t < m; t += markStep) {
      var half = t % labelStep === 0 ? 6 : 3.5, a = this.point(t, R - half), b = this.point(t, R + half);
      d.push("M " + r2(a[0]) + " " + r2(a[1]) + " L " + r2(b[0]) + " " + r2(b[1]));
    }
    svgEl("path", {"class": "tick", d: d.join(" ")}, below);
    for (t = 0; t < m; t += labelStep) {
      if (t && m - t < labelStep / 2) continue;  // too close to 0 across the wrap
      var p = this.point(t, R - 44);
      svgEl("text", {"class": "tick-label", x: r2(p[0]), y: r2(p[1] + 3.6), "text-anchor": "middle"}, below, String(t));
    }
    this.below = below;
    this.layer = svgEl("g", {"class": "dynamic"}, root);
  }

  CircleStage.prototype.angle = function (p) { return 2 * Math.PI * num(p) / this.m; };

  CircleStage.prototype.point = function (p, r) {
    var a = this.angle(p);
    return [this.cx + r * Math.sin(a), this.cy - r * Math.cos(a)];
  };

  CircleStage.prototype.clear = function () {
    while (this.layer.firstChild) this.layer.removeChild(this.layer.firstChild);
  };

  CircleStage.prototype.polygon = function (verts, cls, into) {
    var self = this, g = into || this.below;
    var pts = verts.map(function (v) { var p = self.point(v, self.R); return r2(p[0]) + "," + r2(p[1]); });
    if (verts.length >= 2) {
      svgEl("polygon", {"class": "polygon " + cls, points: pts.join(" "), "data-vertices": verts.join(" ")}, g);
    }
    verts.forEach(function (v) {
      var p = self.point(v, self.R), s = 5;
      svgEl("path", {"class": "polygon-vertex " + cls, "data-tick": v,
                     d: "M " + r2(p[0] - s) + " " + r2(p[1]) + " L " + r2(p[0] + s) + " " + r2(p[1]) +
                        " M " + r2(p[0]) + " " + r2(p[1] - s) + " L " + r2(p[0]) + " " + r2(p[1] + s)}, g);
    });
  };

  CircleStage.prototype.axis = function (ends) {
    var a = this.point(ends[0], this.R + 12), b = this.point(ends[1], this.R + 12);
    svgEl("line", {"class": "axis", x1: r2(a[0]), y1: r2(a[1]), x2: r2(b[0]), y2: r2(b[1]),
                   "data-ends": ends.join(" ")}, this.layer);
  };

  // Committed moves: arcs inside the circle, in layers so that overlapping arcs do not cover each other.
  CircleStage.prototype.arrows = function (moves) {
    var m = this.m, placed = [];
    function overlaps(u, v) {
      for (var k = -1; k <= 1; k++) if (u[0] < v[1] + k * m && v[0] + k * m < u[1]) return true;
      return false;
    }
    for (var j = 0; j < moves.length; j++) {
      var mv = moves[j], p = num(mv.from), t = num(mv.to);
      var delta = mv.direction === -1 ? -mod(p - t, m) : mod(t - p, m);
      var layer = 0;
      if (delta !== 0) {
        var iv = [Math.min(p, p + delta), Math.max(p, p + delta)];
        var used = placed.filter(function (q) { return overlaps(iv, q[1]); }).map(function (q) { return q[0]; });
        while (used.indexOf(layer) >= 0 && layer < 2) layer++;
        placed.push([layer, iv]);
      }
      this.arrow(mv, p, t, delta, layer);
    }
  };

  CircleStage.prototype.arrow = function (mv, p, t, delta, layer) {
    var g = svgEl("g", {"class": "arrow", "data-robot": mv.robot, "data-from": mv.from, "data-target": mv.to,
                        "data-direction": mv.direction}, this.layer);
    var R = this.R, q = this.point(t, R), s = 5;
    if (delta === 0) {
      svgEl("circle", {"class": "stay", cx: r2(q[0]), cy: r2(q[1]), r: 11}, g);
      return;
    }
    var r = R - 14 - 8 * layer, a0 = this.angle(p), a1 = this.angle(p + delta), sgn = delta > 0 ? 1 : -1;
    var head = 9 / r, start = this.point(p, r), rim = this.point(p, R - 7);
    svgEl("line", {"class": "lead", x1: r2(rim[0]), y1: r2(rim[1]), x2: r2(start[0]), y2: r2(start[1])}, g);
    if (Math.abs(a1 - a0) > head) {
      var lineEnd = a1 - sgn * head * 0.8;
      var ex = this.cx + r * Math.sin(lineEnd), ey = this.cy - r * Math.cos(lineEnd);
      var large = Math.abs(lineEnd - a0) > Math.PI ? 1 : 0;
      svgEl("path", {"class": "arc", d: "M " + r2(start[0]) + " " + r2(start[1]) + " A " + r2(r) + " " + r2(r) +
                     " 0 " + large + " " + (sgn > 0 ? 1 : 0) + " " + r2(ex) + " " + r2(ey)}, g);
    }
    var tx = this.cx + r * Math.sin(a1), ty = this.cy - r * Math.cos(a1);
    svgEl("polygon", {points: headPoints(tx, ty, sgn * Math.cos(a1), sgn * Math.sin(a1))}, g);
    svgEl("line", {"class": "drop", x1: r2(tx), y1: r2(ty), x2: r2(q[0]), y2: r2(q[1])}, g);
    svgEl("path", {"class": "target", d: "M " + r2(q[0] - s) + " " + r2(q[1] - s) + " L " + r2(q[0] + s) + " " +
                   r2(q[1] + s) + " M " + r2(q[0] - s) + " " + r2(q[1] + s) + " L " + r2(q[0] + s) + " " + r2(q[1] - s)}, g);
  };

  function headPoints(x, y, ux, uy) {
    var bx = x - ux * 9, by = y - uy * 9, px = -uy * 4.5, py = ux * 4.5;
    return [[x, y], [bx + px, by + py], [bx - px, by - py]].map(function (c) { return r2(c[0]) + "," + r2(c[1]); }).join(" ");
  }

  // The robots that acted: one robot index, or a list of them (a synchronous round).
  function actedSet(acted) { return Array.isArray(acted) ? acted : acted >= 0 ? [acted] : []; }

  // Robots sharing a point (a collision) are drawn as concentric dots, the first the largest, so that
  // none hides another, inside a collision ring.
  function robotRadius(i, members, acted) {
    var k = members.indexOf(i), base = acted.indexOf(i) >= 0 ? 8 : 7;
    return members.length > 1 ? base - 1 + 6 * (members.length - 1 - k) : base;
  }

  // Robots, and one label per occupied point ("r0,r3" when two share it).
  CircleStage.prototype.robots = function (positions, acted) {
    var self = this, groups = {};
    acted = actedSet(acted);
    positions.forEach(function (p, i) { (groups[String(p)] = groups[String(p)] || []).push(i); });
    Object.keys(groups).forEach(function (key) {
      var members = groups[key];
      if (members.length < 2) return;
      var c = self.point(positions[members[0]], self.R);
      svgEl("circle", {"class": "collision", "data-tick": key, "data-robots": members.join(" "), cx: r2(c[0]), cy: r2(c[1]),
                       r: 8 + 6 * members.length}, self.layer);
    });
    var order = positions.map(function (_, i) { return i; }).sort(function (a, b) {
      var ga = groups[String(positions[a])], gb = groups[String(positions[b])];
      return robotRadius(b, gb, acted) - robotRadius(a, ga, acted) || (acted.indexOf(a) >= 0) - (acted.indexOf(b) >= 0);
    });
    order.forEach(function (i) {
      var c = self.point(positions[i], self.R), on = acted.indexOf(i) >= 0;
      svgEl("circle", {"class": "robot" + (on ? " acted" : ""), "data-robot": i, "data-tick": positions[i],
                       cx: r2(c[0]), cy: r2(c[1]), r: robotRadius(i, groups[String(positions[i])], acted),
                       fill: robotColor(i)}, self.layer);
    });
    Object.keys(groups).forEach(function (key) {
      var members = groups[key], a = self.angle(positions[members[0]]), sa = Math.sin(a);
      var anchor = sa > 0.35 ? "start" : sa < -0.35 ? "end" : "middle";
      var c = self.point(positions[members[0]], self.R + 20 + (members.length > 1 ? 6 * members.length : 0));
      var label = svgEl("text", {"class": "robot-label", x: r2(c[0]), y: r2(c[1] + 4.3), "text-anchor": anchor,
                                 "data-robots": members.join(" ")}, self.layer);
      members.forEach(function (i, k) {
        svgEl("tspan", {fill: robotColor(i)}, label, (k ? "," : "") + "r" + i);
      });
    });
  };

  function SegmentStage(parent, length, width) {
    var W = width, H = 150;
    var root = svgEl("svg", {"class": "stage segment-stage", width: W, height: H, viewBox: "0 0 " + W + " " + H,
                             role: "img", "data-length": length}, parent);
    this.svg = root; this.m = length; this.x0 = 34; this.x1 = W - 34; this.y = 64; this.domain = "segment";
    var below = svgEl("g", {"class": "static"}, root), y = this.y, d = [];
    svgEl("line", {"class": "track", x1: this.x0, y1: y, x2: this.x1, y2: y}, below);
    var markStep = length <= 72 ? 1 : niceStep(length, 72), labelStep = niceStep(length, 12);
    if (labelStep % markStep) labelStep = markStep * Math.max(1, Math.round(labelStep / markStep));
    for (var t = 0; t <= length; t += markStep) {
      var half = t % labelStep === 0 || t === length ? 6 : 3.5, x = this.x(t);
      d.push("M " + r2(x) + " " + r2(y - half) + " L " + r2(x) + " " + r2(y + half));
    }
    svgEl("path", {"class": "tick", d: d.join(" ")}, below);
    for (t = 0; t <= length; t += labelStep) {
      svgEl("text", {"class": "tick-label", x: r2(this.x(t)), y: y + 48, "text-anchor": "middle"}, below, String(t));
    }
    if (length % labelStep) {
      svgEl("text", {"class": "tick-label", x: r2(this.x(length)), y: y + 48, "text-anchor": "middle"}, below, String(length));
    }
    this.below = below;
    this.layer = svgEl("g", {"class": "dynamic"}, root);
  }

  SegmentStage.prototype.x = function (p) { return this.x0 + (this.x1 - this.x0) * num(p) / this.m; };

  SegmentStage.prototype.clear = CircleStage.prototype.clear;

  // The paper's targets on the segment (Result r-1), the segment's counterpart of the optimal polygon.
  SegmentStage.prototype.targets = function (ts) {
    var self = this, y = this.y;
    ts.forEach(function (t) {
      var x = self.x(t), s = 5;
      svgEl("path", {"class": "polygon-vertex fixed", "data-tick": t,
                     d: "M " + r2(x - s) + " " + y + " L " + r2(x + s) + " " + y + " M " + r2(x) + " " + (y - s) +
                        " L " + r2(x) + " " + (y + s)}, self.below);
    });
  };

  SegmentStage.prototype.arrows = function (moves) {
    var placed = [];
    for (var j = 0; j < moves.length; j++) {
      var mv = moves[j], p = num(mv.from), t = num(mv.to), iv = [Math.min(p, t), Math.max(p, t)], layer = 0;
      var used = placed.filter(function (q) { return iv[0] < q[1][1] && q[1][0] < iv[1]; }).map(function (q) { return q[0]; });
      while (used.indexOf(layer) >= 0 && layer < 2) layer++;
      placed.push([layer, iv]);
      var g = svgEl("g", {"class": "arrow", "data-robot": mv.robot, "data-from": mv.from, "data-target": mv.to,
                          "data-direction": mv.direction}, this.layer);
      var sx = this.x(p), tx = this.x(t), y = this.y, ay = y + 14 + 8 * layer;
      if (p === t) {
        svgEl("circle", {"class": "stay", cx: r2(sx), cy: y, r: 11}, g);
        continue;
      }
      var sgn = tx > sx ? 1 : -1;
      svgEl("line", {"class": "lead", x1: r2(sx), y1: y + 7, x2: r2(sx), y2: ay}, g);
      if (Math.abs(tx - sx) > 9) svgEl("line", {"class": "arc", x1: r2(sx), y1: ay, x2: r2(tx - sgn * 7), y2: ay}, g);
      svgEl("polygon", {points: headPoints(tx, ay, sgn, 0)}, g);
      svgEl("line", {"class": "drop", x1: r2(tx), y1: ay, x2: r2(tx), y2: y}, g);
    }
  };

  SegmentStage.prototype.robots = function (positions, acted) {
    var self = this, groups = {};
    acted = actedSet(acted);
    positions.forEach(function (p, i) { (groups[String(p)] = groups[String(p)] || []).push(i); });
    Object.keys(groups).forEach(function (key) {
      var members = groups[key];
      if (members.length < 2) return;
      svgEl("circle", {"class": "collision", "data-tick": key, "data-robots": members.join(" "),
                       cx: r2(self.x(positions[members[0]])), cy: self.y, r: 8 + 6 * members.length}, self.layer);
    });
    var order = positions.map(function (_, i) { return i; }).sort(function (a, b) {
      return robotRadius(b, groups[String(positions[b])], acted) - robotRadius(a, groups[String(positions[a])], acted);
    });
    order.forEach(function (i) {
      var p = positions[i];
      svgEl("circle", {"class": "robot" + (acted.indexOf(i) >= 0 ? " acted" : ""), "data-robot": i, "data-tick": p,
                       cx: r2(self.x(p)), cy: self.y, r: robotRadius(i, groups[String(p)], acted), fill: robotColor(i)}, self.layer);
    });
    Object.keys(groups).forEach(function (key, k) {
      var members = groups[key], x = self.x(positions[members[0]]);
      var label = svgEl("text", {"class": "robot-label", x: r2(x), y: self.y - 14 - 13 * (k % 2), "text-anchor": "middle",
                                 "data-robots": members.join(" ")}, self.layer);
      members.forEach(function (i, j) { svgEl("tspan", {fill: robotColor(i)}, label, (j ? "," : "") + "r" + i); });
    });
  };

  // A null Look: a ring around the robot that looked and stays where it is.
  CircleStage.prototype.nullLook = function (robot, p) {
    var c = this.point(p, this.R);
    svgEl("circle", {"class": "null-look-mark", "data-robot": robot, cx: r2(c[0]), cy: r2(c[1]), r: 13}, this.layer);
  };

  SegmentStage.prototype.nullLook = function (robot, p) {
    svgEl("circle", {"class": "null-look-mark", "data-robot": robot, cx: r2(this.x(p)), cy: this.y, r: 13}, this.layer);
  };

  function makeStage(parent, domain, m) {
    return domain === "segment" ? new SegmentStage(parent, m, 520) : new CircleStage(parent, m, 400);
  }

  function legend(parent, items) {
    var box = htmlEl("div", {"class": "viewer-legend"}, parent);
    items.forEach(function (it) { htmlEl("span", {"class": it[0]}, box, it[1]); });
  }

  // --- the trace viewer ----------------------------------------------------------------------------

  var viewers = [];
  var activeViewer = null;

  // The states the controls stop at: every state, or in SSYNC and FSYNC the states between rounds (a
  // round's Looks come first, so a Look after a move or a stop starts the next round).
  function roundStops(tr) {
    var K = tr.steps.length, out = [0];
    for (var k = 1; k <= K; k++) {
      if (tr.scheduler === "async" || k === K || (tr.steps[k].action === "look" && tr.steps[k - 1].action !== "look")) out.push(k);
    }
    return out;
  }

  // A synchronous round in words: its Looks, each robot's moves as one, its stops.
  function roundText(tr, narration, from, to) {
    var parts = [], moved = {}, order = [];
    for (var k = from; k < to; k++) {
      var st = tr.steps[k];
      if (st.action === "move") {
        if (!moved[st.robot]) { moved[st.robot] = []; order.push(st.robot); }
        moved[st.robot].push(st.to);
      } else {
        parts.push((narration[k + 1] || "").replace(/^\d+\. /, ""));
      }
    }
    order.forEach(function (r) {
      var ts = moved[r];
      parts.push("r" + r + " moves " + ts.length + " tick" + (ts.length === 1 ? "" : "s") + " to " + ts[ts.length - 1]);
    });
    return parts.join("; ");
  }

  function TraceViewer(root, view) {
    var T = DATA.traces[view.trace], tr = T.trace, self = this;
    this.root = root; this.T = T; this.tr = tr; this.K = tr.steps.length; this.k = 0;
    this.sync = tr.scheduler !== "async";
    this.stops = roundStops(tr);
    root.setAttribute("data-trace", view.trace);
    root.setAttribute("data-steps", this.K);
    htmlEl("h4", {}, root, view.title);
    var meta = htmlEl("p", {"class": "viewer-meta"}, root);
    meta.appendChild(document.createTextNode(
      tr.domain + " of " + tr.ticks + " ticks, n = " + tr.n + ", " + tr.scheduler +
      (tr.rigid ? " rigid" : " non-rigid delta=" + tr.delta) + ", algorithm " + tr.algorithm + ", property " +
      tr.property + ", " + this.K + " steps" +
      (tr.loop_start === null ? "" : ", a lasso: the run repeats states " + tr.loop_start + " to " + this.K)));
    if (view.file) {
      meta.appendChild(document.createTextNode(" · "));
      htmlEl("a", {href: view.file}, meta, view.file);
    }

    var controls = htmlEl("div", {"class": "viewer-controls"}, root);
    function button(cls, text, title, to) {
      var b = htmlEl("button", {type: "button", "class": cls, title: title}, controls, text);
      b.addEventListener("click", function () { self.show(to()); });
      return b;
    }
    button("step-first", "|\u25C0", "first state (Home)", function () { return 0; });
    var unit = this.sync ? "round" : "step";
    button("step-back", "\u25C0", "back one " + unit + " (left arrow)", function () { return self.stepped(-1); });
    this.slider = htmlEl("input", {type: "range", "class": "step-slider", min: 0, max: this.stops.length - 1, step: 1,
                                   value: 0, "aria-label": this.sync ? "round" : "state"}, controls);
    this.slider.addEventListener("input", function () { self.show(self.stops[Number(self.slider.value)]); });
    button("step-forward", "\u25B6", "forward one " + unit + " (right arrow)", function () { return self.stepped(1); });
    button("step-last", "\u25B6|", "last state (End)", function () { return self.K; });
    this.label = htmlEl("span", {"class": "step-label"}, controls);
    htmlEl("span", {"class": "hint"}, controls, "\u2190 \u2192 Home End");
    this.text = htmlEl("p", {"class": "step-text"}, root);

    var panes = htmlEl("div", {"class": "viewer-panes"}, root);
    this.stage = makeStage(htmlEl("div", {"class": "viewer-picture"}, panes), tr.domain, tr.ticks);
    if (tr.domain === "circle") {
      (T.optimal_polygons || []).forEach(function (p) { self.stage.polygon(p, "optimal"); });
      if (tr.polygon) this.stage.polygon(tr.polygon, "fixed");
    } else {
      this.stage.targets(T.segment_targets || []);
    }
    this.timeline(htmlEl("div", {"class": "viewer-side"}, panes));
    htmlEl("p", {"class": "violation"}, root,
           "violation of " + tr.property + (tr.loop_start === null ? " at the last state" : " (the cycle)") + ": " +
           ((tr.violation && tr.violation.text) || ""));
    var items = [["lg-acted", this.sync ? "the robots that acted in the round" : "the robot that acted in the step"],
                 ["lg-move", this.sync ? "the round's moves (arrow from where a robot looked to its destination)"
                                       : "committed move (arrow to its destination)"]];
    if (tr.steps.some(function (st) { return st.action === "look" && st.target === null; })) {
      items.push(["lg-null-look", "a null Look: the robot looks and stays"]);
    }
    if (tr.states.some(function (st) { var ps = st.map(function (r) { return r.pos; }); return new Set(ps).size < ps.length; })) {
      items.push(["lg-collision", "a collision: robots on one point, drawn inside one another"]);
    }
    if (tr.domain !== "circle") items.push(["lg-fixed", "targets of Result r-1"]);
    else {
      items.push(["lg-fixed", tr.polygon ? "polygon fixed at the start" : "no polygon fixed at the start (its Looks name several)"]);
      items.push(["lg-optimal", "optimal polygons of the start"], ["lg-optimal-now", "optimal polygons of the state"],
                 ["lg-axis", "lines of symmetry of the state"]);
    }
    if (tr.loop_start !== null) items.push(["lg-loop", "the lasso's cycle"]);
    legend(root, items);

    root.addEventListener("focusin", function () { setActive(self); });
    root.addEventListener("pointerdown", function () { setActive(self); });
    viewers.push(this);
    this.show(0);
  }

  // Per-robot lanes (one row a robot, one column a step) above D* per state, on one x scale.
  TraceViewer.prototype.timeline = function (parent) {
    var tr = this.tr, K = this.K, n = tr.n, self = this;
    var cw = Math.max(12, Math.min(28, Math.floor(640 / Math.max(K, 1)))), left = 44, rowH = 20, top = 36;
    var lanesH = n * rowH, plotTop = top + lanesH + 34, plotH = 90, H = plotTop + plotH + 26;
    var W = Math.max(left + K * cw + 30, 440);  // room for the titles of a short trace
    this.cw = cw; this.left = left;
    var s = svgEl("svg", {"class": "timeline", width: W, height: H, viewBox: "0 0 " + W + " " + H}, parent);
    function x(k) { return left + k * cw; }
    this.x = x;
    if (tr.loop_start !== null) {
      svgEl("rect", {"class": "loop-band", x: x(tr.loop_start), y: top - 4, width: x(K) - x(tr.loop_start),
                     height: H - top - 18, "data-from": tr.loop_start, "data-to": K}, s);
      svgEl("text", {"class": "loop-label", x: x(tr.loop_start) + 2, y: top - 8}, s,
            "cycle: states " + tr.loop_start + " to " + K + " (= state " + tr.loop_start + ")");
    }
    this.column = svgEl("rect", {"class": "cursor-column", y: top, width: cw, height: lanesH}, s);
    var lanes = svgEl("g", {"class": "lanes"}, s);
    svgEl("text", {"class": "plot-title", x: 0, y: 12}, lanes, "robot lanes: L look, M move, S stop (shaded: committed)");
    for (var i = 0; i < n; i++) {
      var row = top + i * rowH;
      svgEl("rect", {"class": "lane-row", x: left, y: row + 1, width: K * cw, height: rowH - 2, "data-robot": i}, lanes);
      svgEl("text", {"class": "lane-label", x: left - 8, y: row + 14, "text-anchor": "end", fill: robotColor(i)}, lanes, "r" + i);
      for (var k = 1; k <= K; k++) {
        if (tr.states[k][i].target !== null) {
          svgEl("rect", {"class": "lane-busy", x: x(k - 1), y: row + 6, width: cw, height: rowH - 12}, lanes);
        }
      }
    }
    tr.steps.forEach(function (st, j) {
      var k = j + 1, y = top + st.robot * rowH;
      var cell = svgEl("rect", {"class": "lane-cell action-" + st.action + (st.action === "look" && st.target === null ? " null-look" : ""),
                                x: x(k - 1) + 1, y: y + 2, width: cw - 2, height: rowH - 4, rx: 2,
                                "data-step": k, "data-robot": st.robot, "data-action": st.action}, lanes);
      svgEl("title", {}, cell, self.T.narration[k] || "");
      cell.addEventListener("click", function () { self.show(k); });
      if (cw >= 12) {
        svgEl("text", {"class": "lane-letter", x: x(k - 1) + cw / 2, y: y + 14, "text-anchor": "middle"}, lanes, LETTER[st.action] || "?");
      }
    });

    var plot = svgEl("g", {"class": "dstar-plot"}, s), ds = tr.d_star || [];
    var vals = ds.filter(function (v) { return v !== null && v !== undefined; });
    svgEl("text", {"class": "plot-title", x: 0, y: plotTop - 12}, plot, "D* per state");
    svgEl("line", {"class": "plot-axis", x1: left, y1: plotTop + plotH, x2: x(K), y2: plotTop + plotH}, plot);
    svgEl("line", {"class": "plot-axis", x1: left, y1: plotTop, x2: left, y2: plotTop + plotH}, plot);
    this.points = [];
    if (vals.length) {
      var lo = Math.min.apply(null, vals), hi = Math.max.apply(null, vals);
      var yOf = function (v) { return hi === lo ? plotTop + plotH / 2 : plotTop + plotH - (v - lo) / (hi - lo) * plotH; };
      // lo, hi and the round values between them, a label at least 12 px from the next
      var labels = [lo], every = hi > lo ? niceStep(hi - lo, 4) : 1;
      for (var v0 = Math.ceil(lo / every) * every; v0 < hi; v0 += every) {
        if (v0 > lo && yOf(lo) - yOf(v0) >= 12 && yOf(v0) - yOf(hi) >= 12) labels.push(v0);
      }
      if (hi !== lo) labels.push(hi);
      labels.forEach(function (v1) {
        svgEl("line", {"class": "plot-grid", x1: left, x2: x(K), y1: r2(yOf(v1)), y2: r2(yOf(v1))}, plot);
        svgEl("text", {"class": "plot-label dstar-label", x: left - 6, y: r2(yOf(v1)) + 3, "text-anchor": "end",
                       "data-value": v1}, plot, String(v1));
      });
      var run = [];
      var flush = function () {
        if (run.length > 1) svgEl("polyline", {"class": "dstar-line", points: run.join(" ")}, plot);
        run = [];
      };
      for (var j = 0; j <= K; j++) {
        var v = ds[j];
        if (v === null || v === undefined) { flush(); this.points.push(null); continue; }
        run.push(r2(x(j)) + "," + r2(yOf(v)));
        var pt = svgEl("circle", {"class": "dstar-point", cx: r2(x(j)), cy: r2(yOf(v)), r: 3, "data-state": j, "data-value": v}, plot);
        svgEl("title", {}, pt, "state " + j + ": D* = " + v);
        pt.addEventListener("click", (function (kk) { return function () { self.show(kk); }; })(j));
        this.points.push(pt);
      }
      flush();
    } else {
      svgEl("text", {"class": "plot-label", x: left + 6, y: plotTop + plotH / 2}, plot, "no D* in this trace");
    }
    var tickEvery = niceStep(Math.max(K, 1), 12);
    for (var s0 = 0; s0 <= K; s0 += tickEvery) {
      svgEl("text", {"class": "plot-label", x: x(s0), y: plotTop + plotH + 14, "text-anchor": "middle"}, plot, String(s0));
    }
    svgEl("text", {"class": "plot-label", x: x(K) + 4, y: plotTop + plotH + 14}, plot, K % tickEvery ? String(K) : "");
    this.cursor = svgEl("line", {"class": "cursor", y1: top - 4, y2: plotTop + plotH}, s);
  };

  // The index in this.stops of the first stop at or after state k.
  TraceViewer.prototype.stopOf = function (k) {
    for (var j = 0; j < this.stops.length; j++) if (this.stops[j] >= k) return j;
    return this.stops.length - 1;
  };

  // The state d stops away from the one shown (d = 1: forward, -1: back), within the trace.
  TraceViewer.prototype.stepped = function (d) {
    var j = Math.max(0, Math.min(this.stops.length - 1, this.stopOf(this.k) + d));
    return this.stops[j];
  };

  TraceViewer.prototype.show = function (k) {
    var tr = this.tr, T = this.T, K = this.K;
    k = Math.max(0, Math.min(K, Math.round(Number(k)) || 0));
    var j = this.stopOf(k);
    k = this.stops[j];
    var prev = j ? this.stops[j - 1] : k;  // the shown step or round is steps[prev .. k - 1]
    this.k = k;
    this.root.setAttribute("data-state", k);
    if (this.sync) this.root.setAttribute("data-round", j);
    this.root.classList.toggle("at-end", k === K);
    this.slider.value = j;
    var inLoop = tr.loop_start !== null && k >= tr.loop_start;
    this.label.textContent = this.sync ? "round " + j + " of " + (this.stops.length - 1) + " (state " + k + " of " + K + ")"
                                       : "state " + k + " of " + K;

    var state = tr.states[k], positions = state.map(function (r) { return r.pos; });
    var steps = tr.steps.slice(prev, k), stage = this.stage;
    var acted = [];
    steps.forEach(function (st) { if (acted.indexOf(st.robot) < 0) acted.push(st.robot); });
    stage.clear();
    if (T.state_optimal_polygons) T.state_optimal_polygons[k].forEach(function (p) { stage.polygon(p, "optimal-now", stage.layer); });
    if (T.axes) T.axes[k].forEach(function (a) { stage.axis(a); });
    var dirs = T.directions[k], moves = [];
    if (this.sync) {  // the round's Looks, from where each robot looked (between rounds nobody is committed)
      steps.forEach(function (st) {
        if (st.action === "look" && st.target !== null) {
          moves.push({robot: st.robot, from: tr.states[prev][st.robot].pos, to: st.target, direction: st.direction});
        }
      });
    } else {
      state.forEach(function (r, i) {
        if (r.target !== null) moves.push({robot: i, from: r.pos, to: r.target, direction: dirs[i]});
      });
    }
    stage.arrows(moves);
    steps.forEach(function (st) {
      if (st.action === "look" && st.target === null) stage.nullLook(st.robot, positions[st.robot]);
    });
    stage.robots(positions, acted);

    var text = this.text;
    while (text.firstChild) text.removeChild(text.firstChild);
    text.appendChild(document.createTextNode(
      this.sync && k ? "round " + j + ": " + roundText(tr, T.narration, prev, k) : T.narration[k] || ""));
    var facts = [];
    var ds = tr.d_star ? tr.d_star[k] : null;
    if (ds !== null && ds !== undefined) facts.push("D* = " + ds);
    // A state with two robots on one tick (a collision) is no configuration: no class, no lines of symmetry.
    if (T.classes && T.classes[k]) facts.push("class " + T.classes[k], T.axes[k].length + " line(s) of symmetry");
    else if (new Set(positions.map(String)).size < positions.length) facts.push("a collision: two robots on one point");
    facts.push("robots at " + fmtList(positions));
    htmlEl("br", {}, text);
    text.appendChild(document.createTextNode(facts.join(" \u00B7 ")));
    if (inLoop) {
      htmlEl("br", {}, text);
      htmlEl("span", {"class": "in-loop"}, text, k === tr.loop_start ? "the cycle starts here (state " + k + ")" :
             k === K ? "back at state " + tr.loop_start + ": the cycle repeats forever" : "in the cycle");
    }

    this.cursor.setAttribute("x1", this.x(k));
    this.cursor.setAttribute("x2", this.x(k));
    this.column.setAttribute("x", this.x(prev));
    this.column.setAttribute("width", Math.max(k - prev, 1) * this.cw);
    this.column.style.display = k ? "" : "none";
    this.points.forEach(function (p, i) { if (p) p.classList.toggle("current", i === k); });
  };

  function setActive(v) {
    if (activeViewer === v) return;
    if (activeViewer) activeViewer.root.classList.remove("active");
    activeViewer = v;
    if (v) v.root.classList.add("active");
  }

  // The arrow keys step the viewer last used (the first one until another is used); a slider or a
  // text field keeps its own keys.
  document.addEventListener("keydown", function (e) {
    var v = activeViewer || viewers[0];
    if (!v || e.altKey || e.ctrlKey || e.metaKey) return;
    var t = e.target, tag = t && t.tagName ? t.tagName.toLowerCase() : "";
    if (tag === "input" || tag === "select" || tag === "textarea") return;
    var to = {ArrowRight: v.stepped(1), ArrowLeft: v.stepped(-1), Home: 0, End: v.K}[e.key];
    if (to === undefined) return;
    e.preventDefault();
    v.show(to);
  });

  // --- static pictures -------------------------------------------------------------------------------

  function ConfigView(root, view) {
    htmlEl("h4", {}, root, view.title);
    var meta = [view.domain + " of " + view.ticks + " ticks", "robots at " + fmtList(view.positions)];
    if (view["class"]) meta.push("class " + view["class"]);
    if (view.axes) meta.push(view.axes.length + " line(s) of symmetry");
    htmlEl("p", {"class": "viewer-meta"}, root, meta.join(" \u00B7 "));
    var panes = htmlEl("div", {"class": "viewer-panes"}, root);
    var stage = makeStage(htmlEl("div", {"class": "viewer-picture"}, panes), view.domain, view.ticks);
    if (view.domain === "circle") {
      (view.optimal_polygons || []).forEach(function (p) { stage.polygon(p, "optimal"); });
      if (view.polygon) stage.polygon(view.polygon, "witness");
      (view.axes || []).forEach(function (a) { stage.axis(a); });
    } else {
      stage.targets(view.segment_targets || []);
    }
    var at = {};
    view.positions.forEach(function (p, i) { at[String(p)] = i; });
    stage.arrows(view.arrows.map(function (a) {
      return {robot: at[String(a.from)], from: a.from, to: a.to, direction: a.direction};
    }));
    stage.robots(view.positions, -1);
    var side = htmlEl("div", {"class": "viewer-side"}, panes);
    if (view.text) htmlEl("p", {"class": "config-text"}, side, view.text);
    var keys = Object.keys(view.facts || {});
    if (keys.length) {
      var table = htmlEl("table", {"class": "facts"}, side);
      keys.forEach(function (k) {
        var row = htmlEl("tr", {}, table);
        htmlEl("td", {}, row, k);
        htmlEl("td", {}, row, fmtValue(view.facts[k]));
      });
    }
    var items = [];
    if (view.domain !== "circle") items.push(["lg-fixed", "targets of Result r-1"]);
    else {
      if (view.polygon) items.push(["lg-fixed", view.polygon_label]);
      items.push(["lg-optimal", "optimal polygons"], ["lg-axis", "lines of symmetry"]);
    }
    if (view.arrows.length) items.push(["lg-move", "the assignment or moves of the witness"]);
    legend(root, items);
  }

  // --- the ledger table --------------------------------------------------------------------------------

  function sortable(table) {
    var heads = table.tHead.rows[0].cells, body = table.tBodies[0];
    Array.prototype.forEach.call(heads, function (th, col) {
      th.addEventListener("click", function () {
        var asc = th.getAttribute("aria-sort") !== "ascending";
        Array.prototype.forEach.call(heads, function (h) { h.removeAttribute("aria-sort"); });
        th.setAttribute("aria-sort", asc ? "ascending" : "descending");
        var numeric = th.getAttribute("data-type") === "num";
        var rows = Array.prototype.slice.call(body.rows);
        var key = function (row) {
          var cell = row.cells[col], v = cell.hasAttribute("data-sort") ? cell.getAttribute("data-sort") : cell.textContent;
          return numeric ? Number(v) || 0 : v.trim().toLowerCase();
        };
        rows.sort(function (a, b) {
          var ka = key(a), kb = key(b), c = ka < kb ? -1 : ka > kb ? 1 : 0;
          return asc ? c : -c;
        });
        rows.forEach(function (r) { body.appendChild(r); });
      });
    });
  }

  function filterable(table, input, select, count) {
    var rows = Array.prototype.slice.call(table.tBodies[0].rows);
    function apply() {
      var q = input.value.trim().toLowerCase(), v = select.value, shown = 0;
      rows.forEach(function (r) {
        var ok = (!v || r.getAttribute("data-verdict") === v) && (!q || r.textContent.toLowerCase().indexOf(q) >= 0);
        r.hidden = !ok;
        if (ok) shown++;
      });
      count.textContent = shown + " of " + rows.length + " claims";
    }
    input.addEventListener("input", apply);
    select.addEventListener("change", apply);
    apply();
  }

  var ledger = document.getElementById("ledger-table");
  if (ledger) {
    sortable(ledger);
    filterable(ledger, document.getElementById("ledger-filter"), document.getElementById("ledger-verdict"),
               document.getElementById("ledger-count"));
  }
  Array.prototype.forEach.call(document.querySelectorAll(".trace-viewer[data-view]"), function (el) {
    new TraceViewer(el, DATA.views[Number(el.getAttribute("data-view"))]);
  });
  Array.prototype.forEach.call(document.querySelectorAll(".config-view[data-view]"), function (el) {
    new ConfigView(el, DATA.views[Number(el.getAttribute("data-view"))]);
  });
  document.documentElement.setAttribute("data-ready", "true");
})();
