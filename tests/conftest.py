import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))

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
