"""A class: a teacher leads, the students' pages follow (the protocol, no Panel here).

A teacher opens ``/explorer?teach=1``: this process opens a class with a short code
(``ABCD2``: letters and digits nobody misreads on a projector) and a private token
(whoever holds it leads). Students open ``/explorer?class=CODE`` or type the code.

What a class holds, in this process's memory only (nothing stored, no names):
- the teacher's ``state``: the page's query (app.links: every setting, the method,
  the lesson step, the run beside), and ``clock``: the playhead (t, playing, speed,
  and when it was set, so that a page joining later starts where the teacher's is);
- its ``mode``: ``follow`` (students follow and may leave), ``pause`` (everyone
  follows, no one may leave) or ``free`` (everyone explores alone);
- its members: per page whether it follows, its current values and the pressure
  plateau of its run (for the teacher's picture of the class).

A member is anything with ``notify(what)``, called on the server's event loop when
the class changed for it (``what``: "state", "clock", "mode", "census", "ended");
app.class_link's ClassLink pulls what it needs then, so several changes in a row
cost a follower one update. Only the member that led with the token (``lead``) can
publish, change the mode or gather: a page's crafted message reaches no method here
without it.

Across processes: ``make serve`` runs one process per core behind nginx, and nginx
sends every page of a class to the process that holds it, read off the code's first
character (app.serving.replicas; app.serving.cluster writes the map). A class of 60 is one
process's (benchmarks/class_follow.py measures it), and its runs are computed once.
"""

import hmac
import logging
import secrets
import time

from .serving.replicas import ALPHABET, first_letters, replica

log = logging.getLogger(__name__)

CODE_LENGTH = 5
MODES = ("follow", "pause", "free")
#: a class outlives its teacher's page by this long (a reload), and lives this long at most
GRACE_S = 90.0
LIFETIME_S = 12 * 3600.0
MAX_CLASSES = 200  # per process: a teacher's page opens one; more is a client misbehaving


def normal(text):
    """A typed code as the class's (upper case, spaces and dashes dropped), or None if it
    cannot be one."""
    if not isinstance(text, str):
        return None
    code = text.strip().upper().replace(" ", "").replace("-", "")
    if len(code) != CODE_LENGTH or any(c not in ALPHABET for c in code):
        return None
    return code


class Refused(ValueError):
    """What a member asked of its class was not allowed (the message says why, in one line)."""


class Class:
    """One class (made by ``Classes.open``)."""

    def __init__(self, code, token, state, now):
        self.code, self._token = code, token
        self.state, self.main = state, None
        self.clock = {"t": 0.0, "playing": True, "speed": None, "at": now, "seq": 0}
        self.mode = "follow"
        self.created = now
        self.teacher = None  # the member that leads (None: the teacher's page has gone)
        self.teacher_left = None  # when it went
        self.members = {}  # member -> {"following": bool, "values": dict, "plateau": float or None}
        self.ended = None  # why it ended

    # ----- the teacher -------------------------------------------------------------
    def lead(self, member, token, now):
        """``member`` leads if ``token`` is the class's (a reload of the teacher's page)."""
        if self.ended or not isinstance(token, str) or not hmac.compare_digest(token, self._token):
            return False
        if self.teacher is not None and self.teacher is not member:
            self._send(self.teacher, "census")
        self.members.pop(member, None)
        self.teacher, self.teacher_left = member, None
        self._census()
        return True

    def token_for(self, member):
        """The teacher link's token, for the member that leads only."""
        if member is not self.teacher:
            raise Refused("only the teacher's page holds the teacher link")
        return self._token

    def publish(self, member, state, main=None):
        """The teacher's settings changed: the followers follow. ``main``: the key of
        the teacher's run (a follower can show it before it applies the settings)."""
        self._check_teacher(member)
        if state == self.state:
            return
        self.state, self.main = state, main
        self._tell_followers("state")

    def publish_clock(self, member, t, playing, speed, now):
        self._check_teacher(member)
        self.clock = {"t": float(t), "playing": bool(playing), "speed": speed, "at": now,
                      "seq": self.clock["seq"] + 1}
        self._tell_followers("clock")

    def clock_now(self, now):
        """The teacher's playhead at ``now``: where it was, moved on while it plays (the
        page stops it at its run's end)."""
        c = self.clock
        if c["playing"] and c["speed"]:
            return {**c, "t": c["t"] + c["speed"] * max(0.0, now - c["at"])}
        return dict(c)

    def set_mode(self, member, mode):
        """pause: everyone follows, no one may leave; free: everyone explores alone;
        follow: students follow and may leave (those exploring stay so)."""
        self._check_teacher(member)
        if mode not in MODES:
            raise Refused(f"no class mode {str(mode)[:20]!r}")
        self.mode = mode
        for m, entry in self.members.items():
            if mode == "pause" and not entry["following"]:
                entry["following"] = True
                self._send(m, "state")
            elif mode == "free":
                entry["following"] = False
            self._send(m, "mode")
        self._census()

    def gather(self, member):
        """Everyone back to the teacher's state, following."""
        self._check_teacher(member)
        self.mode = "follow" if self.mode == "free" else self.mode
        for m, entry in self.members.items():
            entry["following"] = True
            self._send(m, "mode")
            self._send(m, "state")
        self._census()

    # ----- the students -----------------------------------------------------------
    def join(self, member):
        """A student's page joins; it follows unless the class explores freely."""
        if self.ended:
            raise Refused(f"class {self.code} has ended")
        self.members[member] = {"following": self.mode != "free", "values": {}, "plateau": None}
        self._census()
        return self.members[member]["following"]

    def leave(self, member, now):
        """A page closed: a student leaves; the teacher's page starts the grace period."""
        if member is self.teacher:
            self.teacher, self.teacher_left = None, now
        elif self.members.pop(member, None) is None:
            return
        self._census()

    def follow(self, member, on):
        """A student leaves follow mode (``on`` False: "explore on my own") or rejoins."""
        entry = self._entry(member)
        if not on and self.mode == "pause":
            raise Refused("the teacher has paused the class: everyone follows for now")
        entry["following"] = bool(on)
        self._census()
        return entry["following"]

    def following(self, member):
        entry = self.members.get(member)
        return bool(entry and entry["following"]) and not self.ended

    def report(self, member, values, plateau):
        """A student's current values and its run's plateau (the teacher's picture)."""
        entry = self._entry(member)
        entry["values"], entry["plateau"] = dict(values), plateau
        if self.mode == "free" and self.teacher is not None:
            self._send(self.teacher, "census")

    # ----- the class as the teacher sees it --------------------------------------------
    def census(self):
        """{"students", "following", "values": [their values dicts], "plateaus": [floats]}."""
        entries = list(self.members.values())
        return {"students": len(entries), "following": sum(e["following"] for e in entries),
                "values": [e["values"] for e in entries if e["values"]],
                "plateaus": [e["plateau"] for e in entries if e["plateau"] is not None]}

    def end(self, why):
        if self.ended:
            return
        self.ended = why
        for m in list(self.members) + ([self.teacher] if self.teacher is not None else []):
            self._send(m, "ended")

    # ----- inside -------------------------------------------------------------
    def _check_teacher(self, member):
        if self.ended:
            raise Refused(f"class {self.code} has ended")
        if member is not self.teacher or member is None:
            raise Refused("only the teacher leads the class")

    def _entry(self, member):
        if self.ended:
            raise Refused(f"class {self.code} has ended")
        entry = self.members.get(member)
        if entry is None:
            raise Refused("this page is not in the class")
        return entry

    def _tell_followers(self, what):
        for m, entry in self.members.items():
            if entry["following"]:
                self._send(m, what)

    def _census(self):
        if self.teacher is not None:
            self._send(self.teacher, "census")

    @staticmethod
    def _send(member, what):
        try:
            member.notify(what)
        except Exception:  # one page's failure is not the class's
            log.exception("a class member's notify failed")


class Classes:
    """The classes of this process, by code."""

    def __init__(self, clock=time.monotonic, where=replica):
        self._classes = {}
        self._clock, self._where = clock, where

    def open(self, teacher, state):
        """A new class led by member ``teacher`` from its ``state``; returns it (the
        teacher link's token: ``token_for(teacher)``)."""
        self.sweep()
        if len(self._classes) >= MAX_CLASSES:
            raise Refused("this server holds as many classes as it can: try again later")
        letters = first_letters(*self._where())
        while True:
            code = secrets.choice(letters) + "".join(secrets.choice(ALPHABET) for _ in range(CODE_LENGTH - 1))
            if code not in self._classes:
                break
        c = Class(code, secrets.token_urlsafe(18), state, self._clock())
        c.teacher = teacher
        self._classes[code] = c
        return c

    def find(self, code):
        """The live class of a typed ``code``; Refused with a one-line reason if none."""
        self.sweep()
        key = normal(code)
        if key is None:
            raise Refused(f"{str(code)[:12]!r} is not a class code ({CODE_LENGTH} letters and digits)")
        c = self._classes.get(key)
        if c is None:
            raise Refused(f"no class {key} here: it has ended, or the code is mistyped")
        return c

    def now(self):
        return self._clock()

    def sweep(self):
        """End the classes whose teacher left more than GRACE_S ago, or older than LIFETIME_S."""
        now = self._clock()
        for code, c in list(self._classes.items()):
            if c.teacher is None and c.teacher_left is not None and now - c.teacher_left > GRACE_S:
                c.end("the teacher has left")
            elif now - c.created > LIFETIME_S:
                c.end("the class is 12 hours old")
            if c.ended:
                del self._classes[code]

    def __len__(self):
        return len(self._classes)


#: this process's classes
CLASSES = Classes()
