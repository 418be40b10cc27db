// The sidebar's form (app/controls.py): one element, its values from the server, its
// changes sent back as messages; a section named in ``disabled`` is hidden; while
// ``locked`` (a class follows its teacher) every input and button is off and a banner
// above them says why.
export function render({ model }) {
  const form = document.createElement("div")
  form.className = "sph1d-form" + (model.dark ? " dark" : "")
  const controls = {}  // name -> {set, inputs}: what values() and disabled() reach
  const blocks = {}  // name -> the element of a text block (texts())
  const make = (tag, cls, text) => {
    const e = document.createElement(tag)
    if (cls) e.className = cls
    if (text != null) e.textContent = text
    return e
  }
  const tip = (text) => {
    const t = make("span", "tip", "?")
    t.tabIndex = 0
    t.dataset.tip = text
    t.setAttribute("role", "note")
    t.setAttribute("aria-label", text)
    return t
  }
  const shown = (c, v) => c.integer ? String(Math.round(Number(v))) : Number(v).toFixed(c.digits)
  const buttons = []  // the form's buttons (locked with the inputs)
  const banner = make("div", "locked")
  banner.setAttribute("role", "status")
  form.appendChild(banner)
  const sent = {}
  const send = (name, value, live = false) => {
    sent[name] = (sent[name] || 0) + 1
    model.send_msg({name, value, seq: sent[name], live})
  }
  const settled = (name) => !sent[name] || (model.acked[name] || 0) >= sent[name]
  function item(c) {
    const row = make("div", "row " + c.kind)
    if (c.name) row.dataset.name = c.name
    if (c.kind === "note") { row.className = "note"; row.innerHTML = c.html; return row }
    if (c.kind === "text") { row.className = "text sph1d-text-" + c.name; blocks[c.name] = row; return row }
    if (c.kind === "buttons") {
      for (const b of c.buttons) {
        const button = make("button", b.primary ? "primary" : "", b.label)
        button.title = b.tip
        button.addEventListener("click", () => model.send_msg({click: b.name}))
        row.appendChild(button)
        buttons.push(button)
      }
      return row
    }
    const head = make("div", "head")
    const label = make("label", "label")
    const id = "sph1d-" + c.name
    label.htmlFor = id
    head.appendChild(label)
    let input, set, inputs
    if (c.kind === "check") {
      input = make("input")
      input.type = "checkbox"
      head.prepend(input)
      label.textContent = c.label
      input.addEventListener("change", () => send(c.name, input.checked))
      set = (v) => { input.checked = !!v }
    } else if (c.kind === "slider") {
      label.textContent = c.label + ": "
      const value = make("span", "value")
      label.appendChild(value)
      input = make("input")
      Object.assign(input, {type: "range", min: c.min, max: c.max, step: c.step})
      // while dragged: the newest value, at most every live_ms (the server's queue runs the
      // newest once the run under way is done)
      let timer = null, last = null
      const live = () => {
        timer = null
        if (Number(input.value) !== last) { last = Number(input.value); send(c.name, last, true) }
      }
      input.addEventListener("input", () => {
        value.textContent = shown(c, input.value)
        if (timer === null) timer = setTimeout(live, model.live_ms)
      })
      input.addEventListener("change", () => {
        if (timer !== null) { clearTimeout(timer); timer = null }
        last = null
        send(c.name, Number(input.value))
      })
      set = (v) => { input.value = v; value.textContent = shown(c, v) }
    } else if (c.kind === "select") {
      label.textContent = c.label
      input = make("select")
      for (const o of c.options) { const opt = make("option", null, o); opt.value = o; input.appendChild(opt) }
      input.addEventListener("change", () => send(c.name, input.value))
      set = (v) => { input.value = v }
    } else if (c.kind === "number") {
      label.textContent = c.label
      input = make("input")
      Object.assign(input, {type: "number", min: c.min, max: c.max, step: c.step})
      input.addEventListener("change", () => send(c.name, input.value))
      set = (v) => { input.value = v }
    } else if (c.kind === "radio") {
      label.textContent = c.label
      input = make("div", "radios")
      input.setAttribute("role", "radiogroup")
      const boxes = c.options.map((o) => {
        const l = make("label", null, o)
        const r = make("input")
        Object.assign(r, {type: "radio", name: id, value: o})
        r.addEventListener("change", () => { if (r.checked) send(c.name, o) })
        l.prepend(r)
        input.appendChild(l)
        return [l, r]
      })
      set = (v) => { for (const [l, r] of boxes) { r.checked = r.value === v; l.classList.toggle("on", r.checked) } }
      inputs = boxes.map(([, r]) => r)
    }
    input.id = id
    input.dataset.name = c.name
    if (c.tip) head.appendChild(tip(c.tip))
    row.appendChild(head)
    if (c.kind !== "check") row.appendChild(input)
    controls[c.name] = {set, inputs: inputs || [input]}
    return row
  }
  const sections = {}  // name -> the <details> of a section that can be hidden (disabled())
  for (const s of model.spec) {
    let box = form
    if (s.title) {
      const d = make("details")
      if (s.name) { d.dataset.name = s.name; sections[s.name] = d }
      d.open = !!s.open
      d.appendChild(make("summary", null, s.title))
      box = make("div", "items")
      d.appendChild(box)
      form.appendChild(d)
    }
    for (const c of s.items) box.appendChild(item(c))
  }
  const values = () => {
    for (const [k, v] of Object.entries(model.values)) if (controls[k] && settled(k)) controls[k].set(v)
  }
  const disabled = () => {
    const off = new Set(model.disabled), locked = !!model.locked
    for (const [k, c] of Object.entries(controls)) for (const i of c.inputs) i.disabled = locked || off.has(k)
    for (const b of buttons) b.disabled = locked
    for (const [k, d] of Object.entries(sections)) d.hidden = off.has(k)
    banner.textContent = model.locked || ""
    banner.hidden = !locked
    form.classList.toggle("is-locked", locked)
  }
  const texts = () => { for (const [k, v] of Object.entries(model.texts)) if (blocks[k]) blocks[k].innerHTML = v }
  values(); disabled(); texts()
  model.on("values", values)
  model.on("acked", values)
  model.on("disabled", disabled)
  model.on("locked", disabled)
  model.on("texts", texts)
  return form
}
