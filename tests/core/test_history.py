"""Undo / redo history: snapshots in, snapshots out, one entry per commit."""
from hypothesis import given
from hypothesis import strategies as st

from kfeditor.core.editing.history import History


def test_starts_with_one_state_and_nothing_to_undo():
    h = History("a")
    assert h.current == "a" and len(h) == 1
    assert not h.can_undo and not h.can_redo
    assert h.undo() is None and h.redo() is None
    assert h.current == "a"


def test_commit_undo_redo_round_trip():
    h = History(0)
    for v in (1, 2, 3):
        h.commit(v, f"set {v}")
    assert h.current == 3 and h.undo_label == "set 3"
    assert h.undo() == 2 and h.undo() == 1
    assert h.redo_label == "set 2"
    assert h.redo() == 2 and h.current == 2
    assert h.can_undo and h.can_redo


def test_commit_after_undo_drops_the_redo_tail():
    h = History("a")
    h.commit("b")
    h.commit("c")
    h.undo()
    h.commit("d")
    assert not h.can_redo
    assert h.labels() == ["open", "edit", "edit"]
    assert h.undo() == "b" and h.undo() == "a"


def test_ids_are_unique_and_return_on_undo_to_saved_state():
    h = History("a")
    saved = h.current_id
    h.commit("b")
    assert h.current_id != saved
    h.undo()
    assert h.current_id == saved          # undo back to the saved state: clean again
    h.commit("c")
    assert h.current_id != saved          # a different branch is not the saved state


def test_reset_forgets_everything():
    h = History("a")
    h.commit("b")
    h.reset("z", "new")
    assert h.current == "z" and len(h) == 1 and not h.can_undo


def test_unbounded():
    h = History(0)
    for v in range(1, 5001):
        h.commit(v)
    n = 0
    while h.undo() is not None:
        n += 1
    assert n == 5000 and h.current == 0


@given(st.lists(st.sampled_from(["commit", "undo", "redo"]), max_size=60))
def test_matches_a_simple_model(ops):
    """Model: a list of states and a cursor."""
    h = History(0)
    model, pos, nxt = [0], 0, 1
    for op in ops:
        if op == "commit":
            h.commit(nxt)
            model = model[:pos + 1] + [nxt]
            pos += 1
            nxt += 1
        elif op == "undo":
            r = h.undo()
            if pos > 0:
                pos -= 1
                assert r == model[pos]
            else:
                assert r is None
        else:
            r = h.redo()
            if pos < len(model) - 1:
                pos += 1
                assert r == model[pos]
            else:
                assert r is None
        assert h.current == model[pos]
        assert h.can_undo == (pos > 0) and h.can_redo == (pos < len(model) - 1)
