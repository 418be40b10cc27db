"""A class in real chromium pages: a teacher's page and two students' (one on a phone),
on one served process. The students join by the link and by typing the code; their
controls lock and follow the teacher's settings and playhead; one explores on its own
and comes back; the teacher's token stays on the teacher's page; a reload of the
teacher's page leads the class on."""

import re

import pytest
from pagejs import FORM, assert_clean, open_page, player, set_control, wait_for

pytestmark = pytest.mark.browser


def _run(page):
    s = player(page)
    return s and s["runs"]["main"] and s["runs"]["main"]["run"]


def _done(page):
    s = player(page)
    return bool(s and s["runs"]["main"] and s["runs"]["main"]["done"])


def _form(page, name):
    return page.evaluate(FORM, name)


def _locked(page):
    return page.evaluate("""() => { for (const root of Object.values(Bokeh.index)) {
      for (const v of root.owner.query((v) => v.model.data && v.model.data.spec !== undefined)) {
        const el = v.shadow_el.querySelector('input[data-name="alpha_rho"]');
        if (el) return el.disabled; } } return null }""")


def test_a_class_follows_its_teacher_in_chromium(server, context, guarded):
    teacher = guarded(context.new_page())
    open_page(teacher, f"{server}/explorer?teach=1")
    wait_for(teacher, lambda: _done(teacher), timeout=90)
    code = teacher.locator(".sph1d-class .code-value").inner_text().strip()
    assert re.fullmatch(r"[A-Z2-9]{5}", code)
    wait_for(teacher, lambda: "#teacher=" in teacher.url and f"class={code}" in teacher.url)
    token = teacher.url.split("#teacher=")[1]

    one = guarded(context.new_page())
    open_page(one, f"{server}/explorer?class={code}")
    phone = guarded(context.browser.new_context(viewport={"width": 390, "height": 844}).new_page())
    open_page(phone, f"{server}/explorer")
    box = phone.locator(".sph1d-class input")
    box.fill(code.lower())  # typed as a student types it
    box.press("Enter")
    wait_for(phone, lambda: f"class={code}" in phone.url
             and "class " + code in phone.locator(".sph1d-class").inner_text(), timeout=60)
    for student in (one, phone):
        wait_for(student, lambda s=student: _done(s), timeout=90)
        assert "following the teacher" in student.locator(".sph1d-class").inner_text()
        assert _locked(student) is True and student.locator(".sph1d-form .locked").is_visible()
        assert token not in student.content() and "#teacher" not in student.url
    wait_for(teacher, lambda: "2 students connected · 2 following" in teacher.locator(".sph1d-class").inner_text())

    # the teacher moves a slider: both students' pages show the teacher's run, and say so in their address
    before = [_run(s) for s in (one, phone)]
    assert set_control(teacher, "alpha_rho", 0.55)
    for student, run in zip((one, phone), before):
        wait_for(student, lambda s=student, r=run: _run(s) != r and _done(s), timeout=60)
        assert _form(student, "alpha_rho") == 0.55 and "alpha_rho=0.55" in student.url
        assert f"class={code}" in student.url

    # the teacher pauses on a frame: the students' playheads rest on the same frame
    teacher.locator(".sph1d-player button.again").click()
    teacher.wait_for_timeout(600)
    teacher.locator(".sph1d-player button.play").click()
    wait_for(teacher, lambda: not player(teacher)["playing"])
    t = player(teacher)["t"]
    assert 0 < t < 0.75
    for student in (one, phone):
        wait_for(student, lambda s=student: not player(s)["playing"] and player(s)["t"] == pytest.approx(t, abs=1e-9))
    teacher.locator(".sph1d-player button.fwd").click()  # one frame on
    t2 = wait_for(teacher, lambda: player(teacher)["t"] > t and player(teacher)["t"])
    wait_for(one, lambda: player(one)["t"] == pytest.approx(t2, abs=1e-9))

    # one student explores on its own, then comes back to where the class is
    one.locator(".sph1d-class button", has_text="explore on my own").click()
    wait_for(one, lambda: _locked(one) is False)
    assert set_control(one, "alpha_rho", 0.2)
    wait_for(one, lambda: "alpha_rho=0.2&" in one.url)  # (a value the page set is not echoed to its form)
    assert set_control(teacher, "alpha_rho", 0.6)
    wait_for(phone, lambda: _form(phone, "alpha_rho") == 0.6)
    assert "alpha_rho=0.2&" in one.url
    wait_for(teacher, lambda: "1 following" in teacher.locator(".sph1d-class").inner_text())
    one.locator(".sph1d-class button", has_text="back to the teacher").click()
    wait_for(one, lambda: _form(one, "alpha_rho") == 0.6 and _locked(one) is True)

    # the teacher's page reloaded: it leads again (its fragment's token), and the class follows
    teacher.reload()
    wait_for(teacher, lambda: teacher.locator(".sph1d-class .code-value").count() == 1, timeout=60)
    assert teacher.locator(".sph1d-class .code-value").inner_text().strip() == code
    assert set_control(teacher, "alpha_rho", 0.65)
    for student in (one, phone):
        wait_for(student, lambda s=student: _form(s, "alpha_rho") == 0.65, timeout=60)
    for page in (teacher, one):
        assert_clean(page)
