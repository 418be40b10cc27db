"""Which of ``make serve``'s processes this is, and which holds a class.

A class (app.classroom) lives in the process that opened it. Its code's first
character names that process: replica k of N makes codes whose first character is
one of ``first_letters(k, N)``, and nginx (app.serving.cluster) sends a page whose
address has ``class=CODE`` there. Each process is told its place by the environment
(``SPH1D_REPLICA=k/N``; one process alone: 0/1).
"""

import os

#: the characters of a class code: no I, L, O, U, 0 or 1 (read off a projector, typed on a phone)
ALPHABET = "ABCDEFGHJKMNPQRSTVWXYZ23456789"


def replica():
    """(index, count) of this process (SPH1D_REPLICA "k/N"; unset or malformed: (0, 1))."""
    text = os.environ.get("SPH1D_REPLICA", "0/1")
    try:
        index, count = (int(v) for v in text.split("/"))
    except ValueError:
        return 0, 1
    return (index, count) if 0 <= index < count <= len(ALPHABET) else (0, 1)


def first_letters(index, count):
    """The first characters of the class codes of replica ``index`` of ``count``."""
    return "".join(c for k, c in enumerate(ALPHABET) if k % count == index)


def replica_of(code, count):
    """The replica of ``count`` whose class ``code`` (upper case) is."""
    return ALPHABET.index(code[0]) % count
