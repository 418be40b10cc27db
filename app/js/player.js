// The explorer's playback, in the browser (app/player.py says what and why): the bar, and
// the wiring of the playhead (clock.js), the runs from the server (runs.js, decoded by
// decode.js) and what a frame writes into the figures (draw.js).
//
// The server sends each run once, as it is computed: a "run" message with what the page
// needs to draw it and its first chunks, then more chunks, then "done" (app/messages.py).
// A requestAnimationFrame loop moves the playhead and writes the frame under it into the
// figures' data sources with {sync: false}: nothing goes back to the server while a run plays,
// except on a teacher's page (the Player's ``lead``), which says each move of its playhead
// (play, pause, scrub, step, speed, a new run) for the class to follow; a following page
// (``follow``) takes them as "clock" messages, its bar locked.

import { inflate } from "./decode.js"
import { Clock, frameAt } from "./clock.js"
import { gaugeData, interfaceData, particleData, referenceData } from "./draw.js"
import { ROLES, Runs } from "./runs.js"

const KEYS = {" ": "space", "ArrowRight": "right", "ArrowLeft": "left", "?": "help"}

function fmt(t) { return "t = " + t.toFixed(4) }

export function render({ model, view }) {
  const doc = view.model.document
  const T = model.targets
  const get = (name) => (T[name] ? doc.get_model_by_id(T[name]) : null)
  // [interfaces source, the y range of its figure] per profile figure
  const lines = (name) => (T[name] || []).map(([source, range]) => [doc.get_model_by_id(source), doc.get_model_by_id(range)])
  const quiet = {sync: false, check_eq: false}
  let shown = -1, looping = false, dirty = false, draws = 0
  let moment = model.moment > 0 ? model.moment : null  // a link's moment, for the first run to open at
  const events = []  // (what, run, performance.now()): when each run's messages came and were drawn (benchmarks)
  const note = (what, run) => { if (events.length < 5000) events.push([what, run, performance.now()]) }
  const clock = new Clock({time: model.time, speed: model.speeds.normal, onPlaying: (on, tell) => {
    play.textContent = on ? "❚❚ pause" : "▶ play"
    play.classList.toggle("on", on)
    if (on) kick()
    else if (tell) report()
    lead()
  }})
  // a teacher's page: its playhead's every move to the server (a dragged scrub bar at most
  // every LEAD_MS, and where it was let go)
  const LEAD_MS = 100
  let led = 0, leadTimer = null
  function lead(now = true) {
    if (!model.lead) return
    if (!now) {
      if (leadTimer === null) leadTimer = setTimeout(() => { leadTimer = null; lead() }, Math.max(0, LEAD_MS - (performance.now() - led)))
      return
    }
    led = performance.now()
    model.send_msg({clock: {t: clock.t, playing: clock.playing, speed: clock.speed}})
  }
  const book = new Runs(inflate, {begin, decoded, done: finished, note, file: download, url: address, readouts,
                                  clock: follow,
                                  status: (role, text) => { if (role === "main") status.textContent = text }})
  const runs = book.runs
  window.__sph1d = {draws: () => draws, events, state: () => ({t: clock.t, playing: clock.playing, speed: clock.speed,
    runs: Object.fromEntries(ROLES.map((r) => [r, runs[r] && {run: runs[r].id, frames: runs[r].frames, done: runs[r].done}]))})}

  // ----- the bar ---------------------------------------------------------------
  const make = (tag, cls, text) => {
    const e = document.createElement(tag)
    if (cls) e.className = cls
    if (text != null) e.textContent = text
    return e
  }
  const bar = make("div", "sph1d-player")
  const row = make("div", "bar")
  const button = (label, tip, cls, fn) => {
    const b = make("button", cls, label)
    b.title = tip
    b.setAttribute("aria-label", tip)
    b.addEventListener("click", fn)
    row.appendChild(b)
    return b
  }
  const play = button("▶ play", "play or pause (space)", "play", () => clock.toggle(runs.main))
  button("◀", "one frame back (←)", "back", () => step(-1))
  button("▶", "one frame forward (→)", "fwd", () => step(1))
  button("⟲ restart", "play from t = 0", "again", () => {
    clock.t = 0
    if (clock.playing) lead()
    clock.setPlaying(true)
  })
  const speeds = make("div", "speeds")
  speeds.setAttribute("role", "radiogroup")
  speeds.title = "playback speed: " + Object.entries(model.speeds).map(([k, v]) => `${k} ${v}`).join(", ") +
    " time units per second"
  const speedButtons = Object.keys(model.speeds).map((name) => {
    const b = make("button", name === "normal" ? "on" : "", name)
    b.dataset.speed = name
    b.addEventListener("click", () => {
      setSpeed(model.speeds[name])
      lead()
    })
    speeds.appendChild(b)
    return b
  })
  row.appendChild(speeds)
  function setSpeed(value) {
    clock.speed = value
    for (const x of speedButtons) x.classList.toggle("on", model.speeds[x.dataset.speed] === value)
  }
  const scrub = make("input", "scrub")
  Object.assign(scrub, {type: "range", min: 0, max: 1, step: "any", value: 0})
  scrub.setAttribute("aria-label", "time: drag to see any computed frame")
  scrub.addEventListener("input", () => { clock.seek(Number(scrub.value)); dirty = true; kick(); lead(false) })
  scrub.addEventListener("change", () => { report(); lead() })
  row.appendChild(scrub)
  const time = make("span", "sph1d-time", fmt(clock.t))
  row.appendChild(time)
  const progress = make("progress", "progress")
  progress.max = 1
  progress.value = 0
  row.appendChild(progress)
  button("?", "keyboard shortcuts (?)", "help", () => help.showModal())
  bar.appendChild(row)
  const status = make("div", "sph1d-status", "")
  bar.appendChild(status)
  // a following page: its bar locked, and it says whose playhead it shows
  const followNote = make("div", "sph1d-follow", "▶ the teacher's playhead: play, pause and scrub follow the teacher")
  bar.insertBefore(followNote, row)
  function locks() {
    for (const b of row.querySelectorAll("button")) if (!b.classList.contains("help")) b.disabled = model.follow
    scrub.disabled = model.follow
    followNote.hidden = !model.follow
    bar.classList.toggle("following", model.follow)
  }
  locks()
  model.on("follow", locks)
  model.on("lead", () => lead())
  const help = make("dialog", "sph1d-help")
  help.innerHTML = model.help_html + '<form method="dialog"><button>close</button></form>'
  bar.appendChild(help)

  // ----- what the playhead shows --------------------------------------------------
  function writeParticles(source, run, k, interfaces) {
    if (!source) return
    source.setv({data: particleData(run, k)}, quiet)
    for (const [linesSource, range] of interfaces) {
      if (linesSource && range) linesSource.setv({data: interfaceData(run, k, range)}, quiet)
    }
  }

  // the time and the slider while playing: ~8 times a second, not every frame (a DOM change
  // makes Bokeh's next paint recompute the page's styles, for every CSS lookup it makes);
  // at rest, at once
  let labelled = 0, pendingLabel = null
  function label(value, now = false) {
    const at = performance.now()
    if (!now && clock.playing && at - labelled < 120) { pendingLabel = value; return }
    labelled = at
    pendingLabel = null
    time.textContent = fmt(value)
    scrub.value = value
  }

  function draw() {
    const main = runs.main
    const k = frameAt(main, clock.t)
    if (k < 0) return
    if (k !== shown || dirty) {
      writeParticles(get("particles"), main, k, lines("interfaces"))
      const j = frameAt(runs.twin, main.t[k])
      if (j >= 0) writeParticles(get("twin_particles"), runs.twin, j, lines("twin_interfaces"))
      const r = frameAt(runs.ref, main.t[k])
      if (r >= 0 && get("ref_profile")) get("ref_profile").setv({data: referenceData(runs.ref, r)}, quiet)
      const head = get("playhead")
      if (head) head.setv({location: main.t[k]}, quiet)
      label(main.t[k])
      if (shown === -1) note("drawn", main.id)
      shown = k
      draws += 1
    }
    dirty = false
  }

  function frame(now) {
    clock.tick(now, runs.main)
    draw()
    if (clock.playing || dirty) requestAnimationFrame(frame)
    else {
      looping = false
      if (pendingLabel !== null) label(pendingLabel, true)
    }
  }
  function kick() {
    if (!looping) { looping = true; clock.last = null; requestAnimationFrame(frame) }
  }

  // ----- the controls ---------------------------------------------------------------
  function report() {  // the playhead into the address (the server gets it with an export)
    const url = new URL(window.location.href), main = runs.main
    const end = main && main.frames > 0 ? main.t[main.frames - 1] : Infinity  // a run still to come: no end yet
    if (!clock.playing && clock.t > 0 && main && clock.t < end) {
      url.searchParams.set("time", clock.t.toFixed(4))
    } else url.searchParams.delete("time")
    window.history.replaceState(null, "", url)
  }
  function step(by) {
    if (!clock.step(runs.main, by)) return
    dirty = true
    kick()
    report()
    lead()
  }
  document.addEventListener("keydown", (e) => {
    const name = KEYS[e.key]
    if (!name || e.ctrlKey || e.metaKey || e.altKey) return
    const target = e.composedPath()[0]
    const tag = (target && target.tagName) || ""
    if (["INPUT", "TEXTAREA", "SELECT"].includes(tag) || (target && target.isContentEditable)) return
    e.preventDefault()
    if (model.follow && name !== "help") return  // the teacher's playhead
    if (name === "space") clock.toggle(runs.main)
    else if (name === "right") step(1)
    else if (name === "left") step(-1)
    else help.showModal()
  })
  document.addEventListener("keyup", (e) => {  // a focused button would click on space's keyup
    if (e.key !== " ") return
    const target = e.composedPath()[0]
    if (!["INPUT", "TEXTAREA", "SELECT"].includes((target && target.tagName) || "")) e.preventDefault()
  })
  window.addEventListener("sph1d-export", (e) => model.send_msg({export: e.detail, time: clock.t}))
  // a tab opened below the plots comes into view: its headers at the top of the screen (a
  // listener here, not a callback on the tabs' model: that would put an object id in the page)
  document.addEventListener("click", (e) => {
    const path = e.composedPath()
    if (!path.some((el) => el.classList && el.classList.contains("bk-tab"))) return
    const tabs = path.find((el) => el.classList && el.classList.contains("sph1d-tabs"))
    if (tabs) requestAnimationFrame(() => tabs.scrollIntoView({block: "start"}))
  })

  // ----- what the runs' messages do to the page ------------------------------------------
  function address(query) {  // the page's settings in its address (the light/dark key kept)
    const url = new URL(window.location.href), keep = url.searchParams.get("theme")
    url.search = query
    if (keep) url.searchParams.set("theme", keep)
    window.history.replaceState(null, "", url)
  }
  function readouts(html) {
    window.__sph1d_readouts = html || ""
    window.dispatchEvent(new CustomEvent("sph1d-readouts", {detail: window.__sph1d_readouts}))
  }
  function download(name, text) {
    const a = document.createElement("a")
    a.href = URL.createObjectURL(new Blob([text], {type: "text/csv"}))
    a.download = name
    document.body.appendChild(a)
    a.click()
    a.remove()
  }
  function begin(role, run, before, msg) {
    if (role !== "main") return
    shown = -1
    clock.begin(before, moment)  // a link to a moment opens paused there
    moment = null
    scrub.max = run.meta.t_end
    scrub.step = run.meta.frame_dt
    progress.value = 0
    if (run.meta.query != null) address(run.meta.query)
    if (!clock.playing) report()  // resting on a moment (a link's): it stays in the address
    lead()
  }
  function follow(msg) {  // the teacher's playhead (a "clock" message)
    if (typeof msg.speed === "number" && msg.speed > 0) setSpeed(msg.speed)
    clock.t = msg.t
    clock.setPlaying(!!msg.playing, false)
    clock.last = null
    dirty = true
    kick()
    report()
  }
  function decoded(role, run, header) {
    if (role === "main" && shown === -1) draw()  // a new run's first frame at once, not a frame later
    if (header.samples) {
      const source = get(role === "main" ? "gauges" : role === "ref" ? "ref_gauges" : null)
      if (source) source.setv({data: gaugeData(run, role, source.columns())}, quiet)
    }
    if (role === "main") {
      const newest = run.t[run.frames - 1]
      progress.value = run.meta.t_end > 0 ? newest / run.meta.t_end : 1
      if (!run.done) status.textContent = `computing run ${run.id}: t = ${newest.toFixed(3)} of ${run.meta.t_end}`
    }
    dirty = true
    kick()
  }
  function finished(role, run, msg) {
    if (role !== "main") return
    status.textContent = msg.text
    progress.value = 1
    readouts(msg.readouts)
    if (!clock.playing) dirty = true
    kick()
  }

  // it asks for the rest when a run it shows is incomplete and nothing has come for a while
  let attached = false
  const asking = setInterval(() => {
    if (!bar.isConnected) {  // not drawn yet, or removed for good (then this view stops asking)
      if (attached) clearInterval(asking)
      return
    }
    attached = true
    if (book.shouldAsk(performance.now())) {
      note("ask", runs.main ? runs.main.id : null)
      model.send_msg({have: book.have()})
    }
  }, 250)

  model.on("moment", () => {  // a link's moment set after the page was built (a page built ahead)
    if (!(model.moment > 0)) return
    if (!runs.main) { moment = model.moment; return }
    clock.seek(model.moment)
    dirty = true
    kick()
    report()
  })
  model.on("msg:custom", (msg) => book.take(msg, performance.now()))
  for (const msg of model.initial) book.take(msg, performance.now())
  model.send_msg({hello: Object.fromEntries(ROLES.map((r) => [r, runs[r] ? runs[r].id : null]))})
  return bar
}
