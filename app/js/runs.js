// The runs the page holds, from the server's messages (app/messages.py names them; no
// DOM here). Per role (main, twin, ref) one run: its meta, its frames decoded in order
// as chunks arrive, and what it has of them, so that a chunk sent twice is taken once
// and the page can say what it lacks (``have``; app.runs.RunControl.resume).

import { emptyRun, decode } from "./decode.js"
import { constant } from "./draw.js"

export const ROLES = ["main", "twin", "ref"]

// how long (ms) a run that is not complete may go without a message before the page asks
export const ASK_MS = 1500

const nothing = () => {}

export class Runs {
  // ``inflate(bytes) -> Promise<ArrayBuffer>``; hooks, each optional: begin(role, run,
  // before, msg), decoded(role, run, header), done(role, run, done), status(role, text),
  // clear(role), url(query), readouts(html), file(name, text), clock(msg), note(what, run id)
  constructor(inflate, hooks = {}) {
    this.inflate = inflate
    this.hooks = {begin: nothing, decoded: nothing, done: nothing, status: nothing, clear: nothing, url: nothing,
                  readouts: nothing, file: nothing, clock: nothing, note: nothing, ...hooks}
    this.runs = {main: null, twin: null, ref: null}
    this.heard = -Infinity  // when the last message came (ms)
    this.asked = -Infinity  // when the page last asked for what it lacks
  }

  // per role [run id, frames from 0 without a gap, whether its end came] (null: no run)
  have() {
    const r = this.runs
    return Object.fromEntries(ROLES.map((k) => [k, r[k] ? [r[k].id, r[k].whole, r[k].ended] : null]))
  }

  // whether the page should ask now for what it lacks: a run it holds is not complete and
  // nothing has come for ASK_MS, nor has it asked within ASK_MS (then it counts as asked)
  shouldAsk(now) {
    const waiting = ROLES.some((k) => this.runs[k] && !this.runs[k].ended)
    if (!waiting || now - this.heard <= ASK_MS || now - this.asked <= ASK_MS) return false
    this.asked = now
    return true
  }

  // one message from the server, at wall clock ``now`` (ms)
  take(msg, now = 0) {
    const h = this.hooks
    this.heard = now
    h.note(msg.kind, msg.run)
    if (msg.kind === "file") { h.file(msg.name, msg.text); return }
    if (msg.kind === "status") { h.status(msg.role, msg.text); return }
    if (msg.kind === "clear") { this.runs[msg.role] = null; h.clear(msg.role); return }
    if (msg.kind === "url") { h.url(msg.query); return }
    if (msg.kind === "readouts") { h.readouts(msg.html); return }
    if (msg.kind === "clock") { h.clock(msg); return }
    let run = this.runs[msg.role]
    if (msg.kind === "run" && !(run && run.id === msg.run && msg.resent)) run = this._begin(msg)
    if (!run || run.id !== msg.run) return  // a run this page no longer shows
    for (const c of msg.chunks || []) {
      if (run.got.has(c.header.first)) continue  // sent again after an ask: already here
      run.got.set(c.header.first, c.header.count)
      while (run.got.has(run.whole)) run.whole += run.got.get(run.whole)  // frames from 0 without a gap
      this._chunk(msg.role, run, c)
    }
    if (msg.done && !run.ended) {
      run.ended = true
      this._finish(msg.role, run, msg.done)
    }
  }

  // every chunk and end taken so far decoded (for tests and benchmarks)
  settled() {
    return Promise.all(ROLES.map((k) => (this.runs[k] ? this.runs[k].queue : null)))
  }

  _begin(msg) {
    const m = msg.meta, before = this.runs[msg.role]
    const run = {...emptyRun(m.n, m.frames), id: msg.run, meta: m, done: false, ended: false, got: new Map(),
                 whole: 0, constant: m.materials ? constant(m) : {}, queue: Promise.resolve()}
    this.runs[msg.role] = run
    this.hooks.begin(msg.role, run, before, msg)
    return run
  }

  // decoded in the order they came, each once inflated; a run replaced meanwhile is dropped
  _chunk(role, run, c) {
    run.queue = run.queue.then(async () => {
      if (this.runs[role] !== run) return
      this.hooks.note("inflating", run.id)
      const raw = await this.inflate(c.data)
      this.hooks.note("inflated", run.id)
      decode(run, c.header, raw)
      this.hooks.note("decoded", run.id)
      if (this.runs[role] === run) this.hooks.decoded(role, run, c.header)
    })
  }

  _finish(role, run, done) {
    run.queue = run.queue.then(() => {
      if (this.runs[role] !== run) return
      run.done = true
      this.hooks.done(role, run, done)
    })
  }
}
