"""Keyboard shortcuts for class: a JSComponent that listens on the whole page.

Space plays or pauses, the right and left arrows step one frame. Keys typed
into an input (a number box, a select, a focused slider) are left to it. A
focused button does not keep them: space would click it (restart, say) and
the arrows would do nothing, while the user asked for play/pause and a step;
Enter still clicks a focused button.
Each press reaches Python as ``press = "key:count"``, so that pressing the
same key twice is two changes.
"""

import param
from panel.custom import JSComponent

SHORTCUTS = (("space", "play / pause"), ("→", "one frame forward"), ("←", "one frame back"),
             ("?", "this help"))


class Keys(JSComponent):
    press = param.String(default="", doc="the last key pressed, as 'key:count'")

    _esm = """
    export function render({ model }) {
      let count = 0
      const wanted = {" ": "space", "ArrowRight": "right", "ArrowLeft": "left", "?": "help"}
      document.addEventListener("keydown", (e) => {
        const name = wanted[e.key]
        if (!name || e.ctrlKey || e.metaKey || e.altKey) return
        const target = e.composedPath()[0]
        const tag = (target && target.tagName) || ""
        if (["INPUT", "TEXTAREA", "SELECT"].includes(tag) || (target && target.isContentEditable)
            || (target && target.classList && target.classList.contains("noUi-handle"))) return
        e.preventDefault()
        count += 1
        model.press = `${name}:${count}`
      })
      // a focused button clicks on space's keyup: the shortcut has already acted
      document.addEventListener("keyup", (e) => {
        if (e.key !== " ") return
        const target = e.composedPath()[0]
        const tag = (target && target.tagName) || ""
        if (!["INPUT", "TEXTAREA", "SELECT"].includes(tag)) e.preventDefault()
      })
      const el = document.createElement("span")
      el.className = "sph1d-keys"
      return el
    }
    """
