// app/js/runs.js: the server's messages (app/messages.py) into the runs the page holds.
import { test } from "node:test"
import assert from "node:assert/strict"
import { ASK_MS, Runs } from "../../app/js/runs.js"
import { inflate } from "../../app/js/decode.js"
import { chunk } from "./wire.mjs"

const meta = {n: 2, frames: 6, gauges: ["A"], t_end: 0.05, frame_dt: 0.01}
const part = (first, count) => chunk({first, times: Array.from({length: count}, (_, k) => 0.01 * (first + k)), n: 2,
                                      fields: {x: Array.from({length: 2 * count}, (_, j) => first * 2 + j)},
                                      scales: [[0, 1]]})

function book() {
  const seen = []
  const hook = (name) => (...args) => seen.push([name, ...args.map((a) => (a && a.id != null ? a.id : a))])
  const r = new Runs(inflate, {begin: hook("begin"), decoded: (role, run, h) => seen.push(["decoded", role, h.first]),
                               done: hook("done"), status: hook("status"), clear: hook("clear"), url: hook("url"),
                               readouts: hook("readouts"), file: hook("file"),
                               clock: (msg) => seen.push(["clock", msg.t, msg.playing, msg.speed])})
  return [r, seen]
}

test("a run's chunks are decoded in the order they came, and its end after them", async () => {
  const [r, seen] = book()
  r.take({kind: "run", role: "main", run: 1, meta, chunks: [await part(0, 2)]})
  r.take({kind: "chunk", role: "main", run: 1, chunks: [await part(2, 4)], done: {text: "done"}})
  await r.settled()
  const run = r.runs.main
  assert.deepEqual([run.frames, run.whole, run.ended, run.done], [6, 6, true, true])
  assert.deepEqual(Array.from(run.f.x.subarray(0, 12)), [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11])
  assert.deepEqual(seen.map((s) => s[0]), ["begin", "decoded", "decoded", "done"])
  assert.deepEqual(r.have(), {main: [1, 6, true], twin: null, ref: null})
})

test("a chunk sent again after an ask is taken once; a gap holds 'whole' back", async () => {
  const [r, seen] = book()
  const a = await part(0, 2), b = await part(2, 2), c = await part(4, 2)
  r.take({kind: "run", role: "main", run: 1, meta, chunks: [a]})
  r.take({kind: "chunk", role: "main", run: 1, chunks: [c]})  // b lost on the way
  assert.deepEqual(r.have().main, [1, 2, false])
  r.take({kind: "chunk", role: "main", run: 1, resent: true, chunks: [a, b, c]})
  await r.settled()
  assert.deepEqual(r.have().main, [1, 6, false])
  assert.equal(seen.filter((s) => s[0] === "decoded").length, 3)
  // a "run" message sent again for the run it has (resent) does not start it over
  r.take({kind: "run", role: "main", run: 1, resent: true, meta, chunks: [a], done: {text: "done"}})
  await r.settled()
  assert.deepEqual(r.have().main, [1, 6, true])
  assert.equal(seen.filter((s) => s[0] === "begin").length, 1)
})

test("a run replaced meanwhile is dropped, and messages of a run not shown are ignored", async () => {
  const [r, seen] = book()
  r.take({kind: "run", role: "main", run: 1, meta, chunks: [await part(0, 2)]})
  r.take({kind: "run", role: "main", run: 2, meta, chunks: []})  // before run 1's chunk is decoded
  r.take({kind: "chunk", role: "main", run: 1, chunks: [await part(2, 2)], done: {text: "late"}})
  await r.settled()
  assert.equal(r.runs.main.id, 2)
  assert.deepEqual(seen.filter((s) => s[0] !== "begin"), [])  // nothing of run 1 drawn or ended
  r.take({kind: "clear", role: "main"})
  assert.equal(r.runs.main, null)
  assert.deepEqual(seen.at(-1), ["clear", "main"])
})

test("the page's own messages: status, address, readouts, a file", () => {
  const [r, seen] = book()
  r.take({kind: "status", role: "main", text: "computing"})
  r.take({kind: "url", query: "preset=test-case"})
  r.take({kind: "readouts", html: "<b>x</b>"})
  r.take({kind: "file", name: "g.csv", text: "t,A"})
  r.take({kind: "clock", t: 0.125, playing: false, speed: 0.05})  // a class's: the teacher's playhead
  assert.deepEqual(seen, [["status", "main", "computing"], ["url", "preset=test-case"], ["readouts", "<b>x</b>"],
                          ["file", "g.csv", "t,A"], ["clock", 0.125, false, 0.05]])
})

test("it asks for what it lacks only when a run is incomplete and nothing came for ASK_MS", async () => {
  const [r] = book()
  assert.equal(r.shouldAsk(1e6), false)  // no run: nothing to ask for
  r.take({kind: "run", role: "main", run: 1, meta, chunks: [await part(0, 2)]}, 1000)
  assert.equal(r.shouldAsk(1000 + ASK_MS), false)
  assert.equal(r.shouldAsk(1001 + ASK_MS), true)
  assert.equal(r.shouldAsk(1002 + ASK_MS), false)  // asked: not again within ASK_MS
  assert.equal(r.shouldAsk(1002 + 2 * ASK_MS), true)
  r.take({kind: "chunk", role: "main", run: 1, chunks: [], done: {text: "done"}}, 9000)
  assert.equal(r.shouldAsk(1e6), false)  // complete
})
