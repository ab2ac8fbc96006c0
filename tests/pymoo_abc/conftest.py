"""Shared fixtures of the pymoo_abc tests."""

import pytest
from pymoo.core.mutation import Mutation


class RecordingMutation(Mutation):
    """Records what it is given and changes nothing."""

    def __init__(self):
        super().__init__(prob=1.0)
        self.calls = []

    def _do(self, problem, X, *args, random_state=None, **kwargs):
        self.calls.append(X.copy())
        return X


@pytest.fixture
def recording_mutation():
    """The :class:`RecordingMutation` class: call it for a fresh spy."""
    return RecordingMutation
