"""kfeditor.core.allocator: glibc's thresholds raised once, nothing elsewhere."""
import ctypes
import sys

import pytest

from kfeditor.core import allocator


@pytest.fixture
def fresh(monkeypatch):
    monkeypatch.setattr(allocator, "_done", None)


def test_sets_the_thresholds_once_on_glibc(fresh, monkeypatch):
    calls = []

    class FakeLibc:
        def __init__(self, name):
            assert name == "libc.so.6"
            self.mallopt = self

        def __call__(self, option, value):
            calls.append((option, value))
            return 1

    monkeypatch.setattr(sys, "platform", "linux")
    monkeypatch.setattr(ctypes, "CDLL", FakeLibc)
    assert allocator.keep_large_blocks() is True
    assert allocator.keep_large_blocks() is True          # the second call does nothing
    assert calls == [(allocator._M_MMAP_THRESHOLD, allocator.MMAP_THRESHOLD),
                     (allocator._M_TRIM_THRESHOLD, allocator.TRIM_THRESHOLD)]


def test_a_refusal_or_no_glibc_is_false_not_an_error(fresh, monkeypatch):
    monkeypatch.setattr(sys, "platform", "linux")

    def no_libc(name):
        raise OSError("not found")
    monkeypatch.setattr(ctypes, "CDLL", no_libc)
    assert allocator.keep_large_blocks() is False
    monkeypatch.setattr(allocator, "_done", None)

    class Refuses:
        def __init__(self, name):
            self.mallopt = lambda option, value: 0
    monkeypatch.setattr(ctypes, "CDLL", Refuses)
    assert allocator.keep_large_blocks() is False
    monkeypatch.setattr(allocator, "_done", None)
    monkeypatch.setattr(sys, "platform", "darwin")
    assert allocator.keep_large_blocks() is False


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="glibc only")
def test_the_real_call_succeeds_here(fresh):
    assert allocator.keep_large_blocks() is True
