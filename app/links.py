"""Lessons and links: the Lesson panel's steps and the page's address (a mixin of
app.session.Explorer, tested through it).

Every setting is in the page's address (``query.encode``), so the link a teacher
copies from the address bar opens the same page for a class; ``?lesson=N`` opens
step N, whose settings then follow like any other; ``time=T`` opens paused at T.
A URL's refused values are said in one line and the defaults kept.
"""

import contextlib
from urllib.parse import urlencode

import numpy as np
import param

from . import query
from .lessons import LESSONS

#: URL keys that belong to the page, not to the Explorer (Panel's ``theme``: the header's light/dark switch)
PAGE_KEYS = ("theme",)


class Links(param.Parameterized):
    """Lessons and the URL of one session (needs ``restart`` and the Settings parameters)."""

    lesson = param.Integer(0, bounds=(0, len(LESSONS)), doc="the Lesson step shown (0: none)")
    lesson_caption = param.String("")

    def _init_links(self):
        self._batch, self._restart_due = 0, False

    @contextlib.contextmanager
    def one_restart(self):
        """Several settings changed together (a preset, a lesson step, a URL's query)
        restart the run once, at the end, with all of them."""
        self._batch += 1
        try:
            yield
        finally:
            self._batch -= 1
            if self._batch == 0 and self._restart_due:
                self._restart_due = False
                self.restart()

    # ----- URL ----------------------------------------------------------
    def settings_query(self):
        """Every setting as a URL query (round-trips through apply_query)."""
        return urlencode(query.encode(self, self.URL_PARAMS))

    def query(self):
        """The page's address query: its settings, and what ``extra_query`` adds."""
        extra = self.extra_query()
        return self.settings_query() + ("&" + urlencode(extra) if extra else "")

    def extra_query(self):
        """Keys of the page's address that are not settings ({}: none)."""
        return {}

    def apply_query(self, args):
        """Apply URL query values; refused ones are reported and the defaults kept.
        ``lesson=N`` first applies step N's settings; the URL's other values win."""
        args = {k: v for k, v in args.items() if k not in PAGE_KEYS}
        updates, errors = query.parse(args, self, self.URL_PARAMS + ("time",))
        with self.one_restart():
            if updates.get("lesson"):
                self.open_lesson(updates.pop("lesson"))
            updates.pop("lesson", None)
            if "preset" in updates:
                self.preset = updates.pop("preset")
            if updates:
                self.param.update(**updates)
                self.keep_explicit_eos(updates)
        if errors:
            self.warn("; ".join(errors))
        return errors

    @classmethod
    def takes_query(cls, args):
        """True if a page already built with the defaults can take the URL query ``args``
        (app.serving.pool): every value accepted and none that shapes the page (PAGE_KEYS)."""
        if any(k in PAGE_KEYS for k in args):
            return False
        return not query.parse(args, cls, cls.URL_PARAMS + ("time",))[1]

    # ----- lessons ----------------------------------------------------------
    def open_lesson(self, k):
        """Step k of LESSONS (1-based): its settings, its caption; 0 closes the lesson."""
        k = int(np.clip(k, 0, len(LESSONS)))
        if k == 0:
            self.param.update(lesson=0, lesson_caption="")
            return
        step = LESSONS[k - 1]
        settings = dict(step["settings"])
        with self.one_restart():
            if "preset" in settings:  # first: a preset sets every control, the step then changes some
                self.preset = settings.pop("preset")
            self.param.update(**settings, lesson=k, lesson_caption=f"**{step['title']}**\n\n{step['caption']}")
            self.keep_explicit_eos(settings)
            self._restart_due = True

    def next_lesson(self, *_):
        self.open_lesson(self.lesson % len(LESSONS) + 1)

    def previous_lesson(self, *_):
        self.open_lesson((self.lesson - 2) % len(LESSONS) + 1 if self.lesson else len(LESSONS))
