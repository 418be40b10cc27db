// The sidebar's class box (app/class_box.py): join a class by its code, follow or
// explore, and, on the teacher's page, the code for the projector, the class's modes and
// the picture of what the class chose (app/class_link.py fills ``census``).
//
// The teacher link's token lives in the page's fragment (#teacher=...), which a browser
// never sends to a server: it is in no request line, so in no log. A page opened from it
// hands it over in a message; the teacher's page writes it there.

const TEACHER = /(?:^#|&)teacher=([A-Za-z0-9_-]+)/

export function tokenIn(hash) {
  const m = TEACHER.exec(hash || "")
  return m ? m[1] : null
}

// the address a student opens for class ``code`` (the settings go: the class's come)
export function joinUrl(href, code) {
  const url = new URL(href), theme = url.searchParams.get("theme")
  url.search = ""
  url.hash = ""
  url.searchParams.set("class", code)
  if (theme) url.searchParams.set("theme", theme)
  return url.toString()
}

// the teacher's private link: the class's address with the token in its fragment
export function teacherUrl(href, code, token) {
  const url = new URL(joinUrl(href, code))
  url.hash = "teacher=" + token
  return url.toString()
}

// a histogram [[label, count]] as rows of bars, the longest as wide as the box
export function bars(rows) {
  const top = Math.max(1, ...rows.map((r) => r[1]))
  return rows.map(([label, n]) => ({label, n, width: Math.round(100 * n / top)}))
}

const MODES = [["follow", "follow me", "students follow; each may explore on their own"],
               ["pause", "pause class", "everyone follows; no one can leave"],
               ["free", "free explore", "everyone explores alone, keeping their settings"]]

export function render({ model }) {
  const box = document.createElement("div")
  box.className = "sph1d-class"
  const make = (tag, cls, text) => {
    const e = document.createElement(tag)
    if (cls) e.className = cls
    if (text != null) e.textContent = text
    return e
  }
  const button = (label, tip, fn, cls = "") => {
    const b = make("button", cls, label)
    b.title = tip
    b.addEventListener("click", fn)
    return b
  }
  const chart = (title, rows, unit) => {
    const wrap = make("div", "chart")
    wrap.appendChild(make("div", "chart-title", title + (unit ? ` (${unit})` : "")))
    for (const r of bars(rows)) {
      const line = make("div", "bar-row")
      line.appendChild(make("span", "bar-label", r.label))
      const bar = make("span", "bar")
      bar.style.width = `calc(${r.width}% * 0.55)`
      line.appendChild(bar)
      line.appendChild(make("span", "bar-n", String(r.n)))
      wrap.appendChild(line)
    }
    return wrap
  }

  function draw() {
    box.replaceChildren()
    const role = model.role
    if (role === "teacher") return drawTeacher()
    if (role === "student") return drawStudent()
    const row = make("div", "join")
    const input = make("input")
    Object.assign(input, {type: "text", placeholder: "class code", maxLength: 12, autocapitalize: "characters",
                          spellcheck: false})
    input.setAttribute("aria-label", "class code")
    const go = () => {
      const code = input.value.toUpperCase().replace(/[\s-]/g, "")
      if (code) window.location.href = joinUrl(window.location.href, code)
    }
    input.addEventListener("keydown", (e) => { if (e.key === "Enter") go() })
    row.appendChild(input)
    row.appendChild(button("join", "follow a class: the code on the teacher's screen", go))
    const teach = make("a", "teach", "teach a class")
    const url = new URL(window.location.href)
    url.searchParams.set("teach", "1")
    url.hash = ""
    teach.href = url.toString()
    teach.title = "open a class on this page: students follow what you show"
    row.appendChild(teach)
    box.appendChild(row)
  }

  function drawStudent() {
    box.appendChild(make("div", "line", `class ${model.code} · ` +
      (model.following ? "following the teacher" : "exploring on your own")))
    if (model.following) {
      const leave = button("explore on my own", "leave follow mode with these settings",
                           () => model.send_msg({follow: false}))
      if (model.mode === "pause") {
        leave.disabled = true
        leave.title = "the teacher has paused the class"
      }
      box.appendChild(leave)
    } else {
      box.appendChild(button("back to the teacher", "follow the teacher again, from where the class is",
                             () => model.send_msg({follow: true}), "primary"))
    }
  }

  function drawTeacher() {
    const code = make("div", "code")
    code.appendChild(make("span", "code-label", "class code "))
    code.appendChild(make("span", "code-value", model.code))
    box.appendChild(code)
    const join = new URL(joinUrl(window.location.href, model.code))
    box.appendChild(make("div", "where", `students type the code, or open ${join.host}${join.pathname}${join.search}`))
    const c = model.census || {}
    box.appendChild(make("div", "line count",
      `${c.students || 0} student${c.students === 1 ? "" : "s"} connected · ${c.following || 0} following`))
    const modes = make("div", "modes")
    modes.setAttribute("role", "radiogroup")
    for (const [name, label, tip] of MODES) {
      const b = button(label, tip, () => model.send_msg({mode: name}), model.mode === name ? "on" : "")
      b.dataset.mode = name
      modes.appendChild(b)
    }
    box.appendChild(modes)
    const row = make("div", "row")
    row.appendChild(button("gather", "everyone back to your settings and playhead, following", () =>
      model.send_msg({gather: true}), "primary"))
    const copy = button("copy teacher link", "a private link that leads this class (a reload, another device): " +
                        "keep it to yourself", async () => {
      const link = teacherUrl(window.location.href, model.code, model.token)
      try { await navigator.clipboard.writeText(link); copy.textContent = "copied" } catch (e) { window.prompt("teacher link", link) }
    })
    row.appendChild(copy)
    box.appendChild(row)
    // during free explore: what the students chose, and where their runs put the plateau
    if (model.mode === "free" && ((c.values && c.values.length) || (c.plateaus && c.plateaus.length))) {
      const pick = make("select", "pick")
      pick.setAttribute("aria-label", "the control the picture shows")
      for (const name of model.pictured) {
        const o = make("option", "", name)
        o.value = name
        o.selected = name === c.pick
        pick.appendChild(o)
      }
      pick.addEventListener("change", () => model.send_msg({pick: pick.value}))
      box.appendChild(pick)
      box.appendChild(chart(`the class's ${c.pick}`, c.values || []))
      if (c.plateaus && c.plateaus.length) box.appendChild(chart("their layer-2 plateau", c.plateaus, c.unit))
    }
    const hash = "#teacher=" + model.token
    if (model.token && window.location.hash !== hash) {  // a reload leads again
      const url = new URL(window.location.href)
      url.hash = hash.slice(1)
      window.history.replaceState(null, "", url)
    }
  }

  const token = tokenIn(window.location.hash)
  if (token && model.role !== "teacher") model.send_msg({lead: token})
  for (const name of ["role", "code", "mode", "following", "census", "token"]) model.on(name, draw)
  draw()
  return box
}
