// ltlfleet live view: draws the run from the WebSocket protocol (docs/live.md), sends
// the viewer's controls. Plain JavaScript, no dependencies, nothing fetched but /ws.
"use strict";
(function () {
  const SVG = "http://www.w3.org/2000/svg";
  const COLOURS = ["#1f77b4", "#2ca02c", "#d62728", "#9467bd", "#ff7f0e", "#17becf",
                   "#8c564b", "#e377c2"];
  const TRAIL_S = 10.0;
  const token = new URLSearchParams(location.search).get("token");
  const $ = (id) => document.getElementById(id);
  const state = { world: null, plans: {}, trails: {}, events: {}, held: null, keys: new Set(),
                  lastDrive: [0, 0], ws: null, colour: {} };

  function el(tag, attrs, parent) {
    const e = document.createElementNS(SVG, tag);
    for (const [k, v] of Object.entries(attrs || {})) e.setAttribute(k, v);
    if (parent) parent.appendChild(e);
    return e;
  }
  function points(poly) { return poly.map((p) => p[0] + "," + p[1]).join(" "); }
  function send(msg) {
    if (token) msg.token = token;
    if (state.ws && state.ws.readyState === WebSocket.OPEN) state.ws.send(JSON.stringify(msg));
  }
  function say(text) { $("message").textContent = text; }

  // ---- world: regions, obstacles, robots' static parts, panel ----
  function drawWorld(w) {
    state.world = w;
    const [x0, y0, x1, y1] = w.bounds;
    $("map").setAttribute("viewBox", [x0 - 0.2, -y1 - 0.2, x1 - x0 + 0.4, y1 - y0 + 0.4].join(" "));
    for (const id of ["regions", "overlays", "obstacles", "plans", "trails", "people", "robots",
                      "labels"]) $(id).replaceChildren();
    for (const r of w.regions) {
      const p = el("polygon", { points: points(r.polygon), class: "region" + (r.blocked ? " blocked" : ""),
                                "data-region": r.name, id: "region-" + r.name }, $("regions"));
      p.addEventListener("click", () => toggleBlock(r.name));
      const t = el("text", { x: r.centre[0], y: -r.centre[1] + 0.1, class: "region-label" }, $("labels"));
      t.textContent = r.name;
    }
    for (const o of w.obstacles) el("polygon", { points: points(o), class: "obstacle" }, $("obstacles"));
    w.robots.forEach((r, i) => {
      const c = COLOURS[i % COLOURS.length];
      state.colour[r.name] = c;
      const g = el("g", { class: "robot", id: "robot-" + r.name, "data-robot": r.name }, $("robots"));
      el("circle", { class: "sensing", r: r.sensing_radius_m, cx: 0, cy: 0, stroke: c }, g);
      el("circle", { class: "footprint", r: r.footprint_radius_m, cx: 0, cy: 0, fill: c }, g);
      el("line", { class: "heading", x1: 0, y1: 0, x2: 0, y2: 0 }, g);
      el("polyline", { class: "trail", stroke: c, points: "", id: "trail-" + r.name }, $("trails"));
      el("g", { id: "plan-" + r.name }, $("plans"));
      state.trails[r.name] = [];
      state.events[r.name] = [];
    });
    w.people.forEach((p) => {
      el("circle", { class: "person", id: "person-" + p.name, r: p.radius_m, cx: 0, cy: 0 }, $("people"));
    });
    drawPanel(w);
  }

  function drawPanel(w) {
    const panel = $("panel");
    panel.replaceChildren();
    for (const r of w.robots) {
      const card = document.createElement("div");
      card.className = "card";
      card.id = "card-" + r.name;
      card.innerHTML =
        '<h3><span class="swatch"></span> <span class="name"></span></h3>' +
        '<div>mode <span class="mode">autonomous</span>, region <span class="region">-</span></div>' +
        '<div>cycles <span class="cycles">0</span>, Büchi set <span class="buchi">-</span></div>' +
        '<div><button class="take" type="button">take over</button> ' +
        '<button class="give" type="button">hand back</button></div>' +
        '<div><input class="task" type="text" spellcheck="false" aria-label="task"> ' +
        '<button class="settask" type="button">set task</button></div>' +
        '<div class="error"></div><ul class="events"></ul>';
      card.querySelector(".swatch").style.background = state.colour[r.name];
      card.querySelector(".name").textContent = r.name + (r.drivable ? "" : " (not drivable)");
      card.querySelector(".take").disabled = !r.drivable;
      card.querySelector(".take").addEventListener("click", () => {
        send({ type: "takeover", robot: r.name });
      });
      card.querySelector(".give").addEventListener("click", () => {
        send({ type: "handback", robot: r.name });
      });
      const submit = () => {
        card.querySelector(".error").textContent = "";
        send({ type: "task", robot: r.name, ltl: card.querySelector(".task").value });
      };
      card.querySelector(".settask").addEventListener("click", submit);
      card.querySelector(".task").addEventListener("keydown", (ev) => {
        ev.stopPropagation();  // typing a formula does not drive the robot
        if (ev.key === "Enter") submit();
      });
      panel.appendChild(card);
    }
  }

  // ---- plan: path, targets, traps, task text ----
  function drawPlan(p) {
    state.plans[p.robot] = p;
    const c = state.colour[p.robot];
    const g = $("plan-" + p.robot);
    if (!g) return;
    g.replaceChildren();
    const regions = Object.fromEntries(state.world.regions.map((r) => [r.name, r]));
    for (const name of p.targets) {
      el("polygon", { points: points(regions[name].polygon), class: "target", fill: c, stroke: c,
                      "data-target": name }, g);
    }
    for (const name of p.traps) {
      el("polygon", { points: points(regions[name].polygon), class: "trap", "data-trap": name }, g);
    }
    el("polyline", { points: points(p.path_xy), class: "plan", stroke: c,
                     "data-path": p.prefix.concat(p.suffix.slice(1)).join(" ") }, g);
    for (const r of state.world.regions) {
      const poly = $("region-" + r.name);
      poly.classList.toggle("runtime-blocked", !r.blocked && p.blocked.includes(r.name));
    }
    const card = $("card-" + p.robot);
    const input = card.querySelector(".task");
    if (document.activeElement !== input) input.value = p.ltl;
  }

  // ---- frame: robots, people, trails, panel, clock ----
  function drawFrame(f) {
    $("clock").textContent = "t = " + f.t_s.toFixed(1) + " s";
    $("clock").setAttribute("data-t", String(f.t_s));
    $("status").textContent = f.status;
    for (const r of f.robots) {
      const g = $("robot-" + r.name);
      if (!g) continue;
      const rad = state.world.robots.find((x) => x.name === r.name).footprint_radius_m;
      for (const c of g.querySelectorAll("circle")) {
        c.setAttribute("cx", r.x_m);
        c.setAttribute("cy", r.y_m);
      }
      const h = g.querySelector("line");
      h.setAttribute("x1", r.x_m); h.setAttribute("y1", r.y_m);
      h.setAttribute("x2", r.x_m + 1.6 * rad * Math.cos(r.theta_rad));
      h.setAttribute("y2", r.y_m + 1.6 * rad * Math.sin(r.theta_rad));
      g.setAttribute("class", "robot " + r.mode);
      g.setAttribute("data-mode", r.mode);
      const trail = state.trails[r.name];
      trail.push([f.t_s, r.x_m, r.y_m]);
      while (trail.length && trail[0][0] < f.t_s - TRAIL_S) trail.shift();
      $("trail-" + r.name).setAttribute("points", trail.map((p) => p[1] + "," + p[2]).join(" "));
      const card = $("card-" + r.name);
      card.querySelector(".mode").textContent = r.mode + (state.held === r.name ? " (you)" : "");
      card.querySelector(".mode").className = "mode " + r.mode;
      card.querySelector(".region").textContent = r.region || "-";
      card.querySelector(".cycles").textContent = r.cycles === null ? "-" : r.cycles;
      card.querySelector(".buchi").textContent = "{" + r.buchi.join(", ") + "}";
    }
    for (const p of f.people) {
      const c = $("person-" + p.name);
      if (c) { c.setAttribute("cx", p.x_m); c.setAttribute("cy", p.y_m); }
    }
    for (const e of f.events) {
      const list = state.events[e.robot];
      if (!list) continue;
      list.push(e);
      if (list.length > 8) list.shift();
      const ul = $("card-" + e.robot).querySelector(".events");
      ul.replaceChildren(...list.map((x) => {
        const li = document.createElement("li");
        li.textContent = x.t_s.toFixed(1) + " s " + x.kind + (x.detail ? ": " + x.detail : "");
        return li;
      }));
    }
  }

  function onError(m) {
    if (m.of === "task" && m.robot) {
      const where = m.column ? "column " + m.column + ": " : "";
      $("card-" + m.robot).querySelector(".error").textContent = where + m.message;
    } else {
      say(m.message);
    }
    if (m.of === "takeover" && state.held === m.robot) state.held = null;
  }

  function onAck(m) {
    if (m.of === "takeover") { state.held = m.robot; say("driving " + m.robot); }
    if (m.of === "handback" && state.held === m.robot) { state.held = null; say(""); }
    if (m.of === "task") $("card-" + m.robot).querySelector(".error").textContent = "";
  }

  function toggleBlock(name) {
    const r = state.world.regions.find((x) => x.name === name);
    if (r.blocked) { say(name + " is a static obstacle"); return; }
    const plan = Object.values(state.plans)[0];
    const blocked = plan ? plan.blocked.includes(name) : false;
    send({ type: blocked ? "unblock" : "block", region: name });
  }

  // ---- driving: keyboard and gamepad ----
  const KEYS = { ArrowUp: "f", w: "f", W: "f", ArrowDown: "b", s: "b", S: "b",
                 ArrowLeft: "l", a: "l", A: "l", ArrowRight: "r", d: "r", D: "r" };
  function heldBounds() {
    return state.world.robots.find((x) => x.name === state.held);
  }
  function keyCommand() {
    const k = state.keys;
    const b = heldBounds();
    const v = ((k.has("f") ? 1 : 0) - (k.has("b") ? 1 : 0)) * b.v_max_mps;
    const w = ((k.has("l") ? 1 : 0) - (k.has("r") ? 1 : 0)) * b.w_max_radps;
    return [v, w];
  }
  function padCommand() {
    const pads = navigator.getGamepads ? navigator.getGamepads() : [];
    for (const p of pads) {
      if (!p || p.axes.length < 2) continue;
      const dz = (x) => (Math.abs(x) < 0.1 ? 0 : (x - Math.sign(x) * 0.1) / 0.9);
      const b = heldBounds();
      const v = -dz(p.axes[1]) * b.v_max_mps;
      const w = -dz(p.axes[0]) * b.w_max_radps;
      if (v !== 0 || w !== 0) return [v, w];
    }
    return null;
  }
  function driveTick() {
    if (state.held) {
      const cmd = state.keys.size ? keyCommand() : padCommand();
      if (cmd) {
        send({ type: "drive", robot: state.held, v_mps: cmd[0], w_radps: cmd[1] });
        state.lastDrive = cmd;
      } else if (state.lastDrive[0] !== 0 || state.lastDrive[1] !== 0) {
        send({ type: "drive", robot: state.held, v_mps: 0, w_radps: 0 });  // released
        state.lastDrive = [0, 0];
      }
    }
  }
  document.addEventListener("keydown", (ev) => {
    const k = KEYS[ev.key];
    if (k && state.held) { state.keys.add(k); ev.preventDefault(); driveTick(); }
  });
  document.addEventListener("keyup", (ev) => {
    const k = KEYS[ev.key];
    if (k) { state.keys.delete(k); driveTick(); }
  });
  setInterval(driveTick, 100);

  // ---- controls ----
  $("pause").addEventListener("click", () => send({ type: "pause" }));
  $("resume").addEventListener("click", () => send({ type: "resume" }));
  $("step").addEventListener("click", () => send({ type: "step" }));
  $("speed").addEventListener("change", (ev) => send({ type: "speed", speed: Number(ev.target.value) }));

  // ---- connection ----
  function connect() {
    const ws = new WebSocket((location.protocol === "https:" ? "wss://" : "ws://") + location.host + "/ws");
    state.ws = ws;
    ws.onopen = () => { $("status").textContent = "connected"; };
    ws.onclose = () => { $("status").textContent = "disconnected"; state.held = null; };
    ws.onmessage = (ev) => {
      const m = JSON.parse(ev.data);
      if (m.type === "world") drawWorld(m);
      else if (m.type === "plan" && state.world) drawPlan(m);
      else if (m.type === "frame" && state.world) drawFrame(m);
      else if (m.type === "status") {
        $("status").textContent = m.state;
        const sel = $("speed");
        if (document.activeElement !== sel) sel.value = String(m.speed);
      }
      else if (m.type === "error") onError(m);
      else if (m.type === "ack") onAck(m);
    };
  }
  connect();
})();
