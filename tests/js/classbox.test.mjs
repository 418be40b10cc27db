// app/js/classbox.js: the teacher link's token in the fragment, the addresses a class uses,
// and the teacher's histogram bars.
import { test } from "node:test"
import assert from "node:assert/strict"
import { bars, joinUrl, teacherUrl, tokenIn } from "../../app/js/classbox.js"

const page = "http://host:5006/explorer?alpha_rho=0.3&theme=dark&class=OLD22#teacher=abc"

test("the token is read from the fragment only, and only its own characters", () => {
  assert.equal(tokenIn("#teacher=Ab_9-x"), "Ab_9-x")
  assert.equal(tokenIn("#x=1&teacher=tok"), "tok")
  assert.equal(tokenIn("#teacher=a<b"), "a")
  assert.equal(tokenIn(""), null)
  assert.equal(tokenIn("#teachers=abc"), null)
  assert.equal(tokenIn(undefined), null)
})

test("a student's address names the class only (and keeps the light/dark choice): no settings, no fragment", () => {
  const url = new URL(joinUrl(page, "K7QF2"))
  assert.equal(url.pathname, "/explorer")
  assert.deepEqual([...url.searchParams.keys()].sort(), ["class", "theme"])
  assert.equal(url.searchParams.get("class"), "K7QF2")
  assert.equal(url.hash, "")
  assert.equal(new URL(joinUrl("http://h/explorer?lesson=2", "ABCDE")).search, "?class=ABCDE")
})

test("the teacher link is the class's address with the token in its fragment", () => {
  const url = new URL(teacherUrl(page, "K7QF2", "s3cret"))
  assert.equal(url.searchParams.get("class"), "K7QF2")
  assert.equal(url.hash, "#teacher=s3cret")
  assert.equal(tokenIn(url.hash), "s3cret")
  assert.ok(!url.search.includes("s3cret"))  // in no request line a server logs
})

test("bars: the longest as wide as the box, the others in proportion, an empty chart none", () => {
  assert.deepEqual(bars([["a", 2], ["b", 4], ["c", 0]]).map((b) => b.width), [50, 100, 0])
  assert.deepEqual(bars([["a", 0]]).map((b) => [b.label, b.n, b.width]), [["a", 0, 0]])
  assert.deepEqual(bars([]), [])
})
