"""A class without a browser (app.classroom, app.class_link): the teacher opens it, students
join by its code, follow the teacher's settings and playhead, leave and rejoin; the teacher
pauses, frees and gathers the class; a class ends when its teacher has gone; a wrong code
and a crafted message change nothing. Each page is an Explorer with its sidebar built
(its ClassBox and form) and a stand-in for its player (fakepage.Page)."""

from urllib.parse import parse_qs

import pytest
from fakepage import Page

from app import class_link, classroom
from app.serving.replicas import ALPHABET, first_letters, replica_of
from app.sidebar import controls


class Clock:
    def __init__(self):
        self.now = 1000.0

    def __call__(self):
        return self.now


@pytest.fixture
def clock(monkeypatch):
    """A fresh set of classes on a clock the test moves."""
    c = Clock()
    monkeypatch.setattr(class_link, "CLASSES", classroom.Classes(clock=c))
    return c


@pytest.fixture
def opened(explorer_factory, clock):
    """``opened(query)`` -> (explorer, Page): a page opened at ``query``, its sidebar built, its run started."""
    def make(query=None):
        e = explorer_factory(preset="test-case")
        shown = Page(e)
        controls(e)
        e.apply_query(parse_qs(query or ""))
        e.start()
        return e, shown
    return make


def _teacher(opened):
    t, tp = opened("teach=1")
    return t, tp, t.class_link.klass.code


def _settings(e):
    return parse_qs(e.settings_query())


def test_a_class_code_is_short_unambiguous_and_names_its_process():
    codes = {classroom.Classes(where=lambda: (1, 2)).open(object(), "").code for _ in range(50)}
    assert all(len(c) == classroom.CODE_LENGTH and set(c) <= set(ALPHABET) for c in codes)
    assert not set("ILOU01") & set(ALPHABET)
    assert all(c[0] in first_letters(1, 2) and replica_of(c, 2) == 1 for c in codes)
    assert set(first_letters(0, 2)) | set(first_letters(1, 2)) == set(ALPHABET)
    assert not set(first_letters(0, 2)) & set(first_letters(1, 2))
    assert classroom.normal(" ab-c d2 ") == "ABCD2" and classroom.normal("ABCD1") is None


def test_the_teacher_opens_a_class_and_the_token_stays_on_the_teachers_page(opened):
    t, tp, code = _teacher(opened)
    assert t.class_link.role == "teacher" and t.class_link.box.role == "teacher"
    token = t.class_link.box.token
    assert len(token) >= 20 and t.class_link.box.code == code
    assert parse_qs(t.query())["class"] == [code] and "teach" not in t.query()
    s, sp = opened(f"class={code.lower()}")
    assert s.class_link.role == "student" and s.class_link.following()
    seen = repr(sp.messages) + repr(s.class_link.box.param.values()) + s.query()
    assert token not in seen and token not in repr(tp.messages) and token not in t.query()


def test_followers_take_the_teachers_settings_lesson_method_and_run_beside(opened, tick_until):
    t, tp, code = _teacher(opened)
    s1, p1 = opened(f"class={code}")
    s2, p2 = opened(f"class={code}&alpha_rho=1.5")  # the class's settings win over the link's
    assert s2.alpha_rho == t.alpha_rho
    t.alpha_rho = 0.7
    t.open_lesson(3)
    t.param.update(side_by_side=True, twin="method")
    for s in (s1, s2):
        assert _settings(s) == _settings(t)
        assert s.lesson == 3 and s.side_by_side and s.twin == "method"
        assert parse_qs(s.query())["class"] == [code]  # its address holds what it shows, and the class
        # one computation for the class: the follower shows the teacher's own run record
        assert s.runs.record("main") is t.runs.record("main")
        assert s.runs.record("twin") is t.runs.record("twin")
    assert t.class_link.box.census["students"] == 2 and t.class_link.box.census["following"] == 2


def test_followers_take_the_teachers_playhead_and_a_late_page_starts_where_it_is(opened, clock):
    t, tp, code = _teacher(opened)
    s, sp = opened(f"class={code}")
    assert t.player.lead and not t.player.follow and s.player.follow and not s.player.lead
    t.player._handle_msg({"clock": {"t": 0.125, "playing": False, "speed": 0.05}})
    assert sp.sent("clock")[-1] == {"kind": "clock", "t": 0.125, "playing": False, "speed": 0.05}
    t.player._handle_msg({"clock": {"t": 0.2, "playing": True, "speed": 0.25}})
    clock.now += 0.4  # 0.4 s later a student joins: the teacher's playhead has moved 0.1 on
    late, lp = opened(f"class={code}")
    assert lp.sent("clock")[-1]["t"] == pytest.approx(0.2 + 0.25 * 0.4) and lp.sent("clock")[-1]["playing"]
    # a student's player cannot move the class's playhead, nor can a malformed one
    s.player._handle_msg({"clock": {"t": 0.5, "playing": True, "speed": 1.0}})
    t.player._handle_msg({"clock": {"t": "0.5", "playing": True}})
    t.player._handle_msg({"clock": {"t": float("nan"), "playing": True}})
    assert t.class_link.klass.clock["t"] == 0.2


def test_a_student_leaves_explores_and_rejoins_at_the_teachers_state(opened):
    t, tp, code = _teacher(opened)
    s, sp = opened(f"class={code}")
    form = s.class_link.form
    assert form.locked == class_link.LOCKED
    form._take({"name": "alpha_rho", "value": 0.3, "seq": 1})  # locked: refused, said
    assert s.alpha_rho == t.alpha_rho and s.message == class_link.LOCKED
    s.class_link.take({"follow": False})
    assert not s.class_link.following() and form.locked == "" and not s.player.follow
    form._take({"name": "alpha_rho", "value": 0.3, "seq": 2})
    t.alpha_rho = 0.9  # the teacher moves on; the student explores on
    assert s.alpha_rho == 0.3 and s.class_link.box.role == "student" and not s.class_link.box.following
    assert t.class_link.box.census["following"] == 0
    s.class_link.take({"follow": True})
    assert s.alpha_rho == 0.9 and s.class_link.following() and form.locked == class_link.LOCKED
    assert sp.sent("clock"), "a page back with the teacher takes the teacher's playhead"


def test_pause_keeps_everyone_following_free_lets_go_and_gather_brings_back(opened):
    t, tp, code = _teacher(opened)
    a, _ = opened(f"class={code}")
    b, _ = opened(f"class={code}")
    b.class_link.take({"follow": False})
    b.class_link.form._take({"name": "gap", "value": 0.05, "seq": 1})
    t.class_link.take({"mode": "pause"})
    assert a.class_link.following() and b.class_link.following() and b.gap == t.gap
    assert b.class_link.form.locked == class_link.PAUSED
    b.class_link.take({"follow": False})  # nobody leaves a paused class
    assert b.class_link.following() and "paused" in b.message
    t.class_link.take({"mode": "free"})
    assert not a.class_link.following() and not b.class_link.following()
    a.class_link.form._take({"name": "alpha_rho", "value": 0.2, "seq": 1})
    t.alpha_rho = 1.1
    assert a.alpha_rho == 0.2  # free explore keeps each student's own settings
    t.class_link.take({"gather": True})
    assert a.class_link.following() and b.class_link.following()
    assert _settings(a) == _settings(t) == _settings(b) and t.class_link.klass.mode == "follow"


def test_a_student_cannot_drive_the_class_with_crafted_messages(opened):
    t, tp, code = _teacher(opened)
    s, sp = opened(f"class={code}")
    before = (t.class_link.klass.mode, t.class_link.klass.state)
    for msg in ({"mode": "free"}, {"gather": True}, {"pick": "gap"}, {"mode": "pause"},
                {"lead": "not-the-token"}, {"lead": 12}, {"follow": "yes"}):
        s.class_link.take(msg)
    assert (t.class_link.klass.mode, t.class_link.klass.state) == before
    assert s.class_link.role == "student" and t.class_link.role == "teacher"
    with pytest.raises(classroom.Refused):
        t.class_link.klass.publish(s.class_link, "alpha_rho=0.1")
    assert s.class_link.following()  # {"follow": "yes"} is no choice: nothing changed


def test_the_teachers_reload_leads_the_class_on_and_the_followers_keep_following(opened, clock):
    t, tp, code = _teacher(opened)
    token = t.class_link.box.token
    s, sp = opened(f"class={code}")
    t.close()  # the page reloads: its session ends, the class waits
    clock.now += classroom.GRACE_S - 1
    class_link.CLASSES.sweep()
    again, ap = opened(f"class={code}&" + t.settings_query())
    assert again.class_link.role == "student"
    again.class_link.take({"lead": token})  # its fragment's token
    assert again.class_link.role == "teacher" and again.class_link.box.token == token
    again.alpha_rho = 0.45
    assert s.alpha_rho == 0.45 and s.class_link.following()
    assert again.class_link.box.census["students"] == 1


def test_a_class_ends_when_its_teacher_has_gone_or_after_12_hours(opened, clock):
    t, tp, code = _teacher(opened)
    s, sp = opened(f"class={code}")
    t.close()
    clock.now += classroom.GRACE_S + 1
    class_link.CLASSES.sweep()
    assert s.class_link.role == "" and s.class_link.form.locked == "" and not s.player.follow
    assert f"class {code} has ended" in s.message and "class=" not in s.query()
    late, _ = opened(f"class={code}")
    assert late.class_link.role == "" and "no class" in late.message
    t2, _, code2 = _teacher(opened)
    s2, _ = opened(f"class={code2}")
    clock.now += classroom.LIFETIME_S + 1
    class_link.CLASSES.sweep()
    assert s2.class_link.role == "" and "12 hours" in s2.message and len(class_link.CLASSES) == 0


@pytest.mark.parametrize("code", ["ZZZZZ", "abc", "A" * 40, "<b>x</b>"])
def test_a_wrong_code_says_so_and_leaves_a_normal_page(opened, code):
    from urllib.parse import urlencode
    s, sp = opened(urlencode({"class": code}))
    assert s.class_link.role == "" and s.class_link.form.locked == "" and not s.player.follow
    assert ("no class" in s.message or "is not a class code" in s.message) and len(s.message) < 120
    assert "class=" not in s.query()


def test_the_teacher_sees_how_many_follow_and_what_the_class_chose(opened, tick_until):
    t, tp, code = _teacher(opened)
    studs = [opened(f"class={code}")[0] for _ in range(4)]
    t.class_link.take({"mode": "free"})
    for k, s in enumerate(studs):
        s.class_link.form._take({"name": "alpha_rho", "value": [0.1, 0.1, 0.9, 1.9][k], "seq": 1})
    for s in studs:
        s.runs.wait(120)
        tick_until(s, lambda s=s: s.runs.shown("main").status == "done")
    census = t.class_link.box.census
    assert census["students"] == 4 and census["following"] == 0 and census["pick"] == "alpha_rho"
    counts = dict(census["values"])
    assert sum(counts.values()) == 4 and counts["0.00-0.25"] == 2 and counts["1.75-2.00"] == 1
    assert census["reported"] == 4 and sum(n for _, n in census["plateaus"]) == 4
    t.class_link.take({"pick": "gap"})
    assert t.class_link.box.census["pick"] == "gap"
    # a follower of a free class in the test case: the teacher's plateau is the exact one's range
    assert all(p is not None for p in [class_link.plateau(s.runs.shown("main"), None) for s in studs])
