import signal
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))

# The signal tests deliver SIGINT to the commands they start, as a terminal's Ctrl-C does. A
# shell without job control starts a background job (``cmd &``) with SIGINT ignored, and an
# ignored signal stays ignored in every child, so there SIGINT could never reach a command
# and those tests would measure the environment, not wormsym. The session therefore runs
# with Python's own SIGINT handler, which the commands it starts see as the default action.
if signal.getsignal(signal.SIGINT) == signal.SIG_IGN:
    signal.signal(signal.SIGINT, signal.default_int_handler)

import pytest  # noqa: E402
from hypothesis import HealthCheck, Phase, settings  # noqa: E402

# exact symbolic simulations are slow per example: few examples, no deadline
settings.register_profile(
    "wormsym",
    max_examples=8,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
    derandomize=False,  # a fixed --hypothesis-seed (pyproject) instead: tests share points
    # no shrinking: every example is an exact symbolic computation; a failure is
    # reported with its inputs as found
    phases=[Phase.explicit, Phase.reuse, Phase.generate],
    print_blob=True,
)
settings.load_profile("wormsym")


#: test modules whose tests run on one pytest-xdist worker, in collection order (module
#: path -> group). The book's tests share one build in ``_build``: two workers building it
#: at once would overwrite each other; the other modules build expensive module fixtures
#: (compiled languages, the reproduction) once and draw shared random points in order.
#: (xdist's own ``xdist_group`` marks rename node ids, which pytest 9 no longer allows.)
XDIST_GROUPS = {
    "tests/test_book.py": "book",
    "tests/verbs/test_book.py": "book",
    "tests/export/test_languages.py": "languages",
    "tests/paper/test_reproduce.py": "reproduce",
}


def pytest_configure(config):
    """Byte-compile the package once, before any worker or subprocess imports it.

    With ``PYTHONDONTWRITEBYTECODE`` set (as on some machines), every pytest worker and
    every ``python -m wormsym`` the tests start would compile the package again.
    """
    if not hasattr(config, "workerinput"):  # the controller (or a run without xdist)
        from wormsym.verbs.book import compile_package  # what the book build does

        compile_package()


def _group(nodeid: str) -> str | None:
    return XDIST_GROUPS.get(nodeid.split("::", 1)[0])


@pytest.hookimpl(optionalhook=True)
def pytest_xdist_make_scheduler(config, log):
    """``pytest -n N`` (``--dist load`` or ``loadgroup``): the groups above, the rest one by one."""
    if config.getvalue("dist") not in ("load", "loadgroup"):
        return None
    from xdist.scheduler import LoadGroupScheduling

    class Grouped(LoadGroupScheduling):
        def _split_scope(self, nodeid: str) -> str:
            return _group(nodeid) or super()._split_scope(nodeid)

    return Grouped(config, log)


def pytest_collection_modifyitems(session, config, items):
    """Under xdist: the grouped tests first, the book's first (the longest unit of work).

    Every worker reorders the same collection the same way, so the workers agree.
    """
    import os

    if not os.environ.get("PYTEST_XDIST_WORKER"):
        return
    rank = {"book": 0}
    items.sort(
        key=lambda item: rank.get(_group(item.nodeid) or "", 1 if _group(item.nodeid) else 2)
    )
