"""Shared fixtures: small scenes built as dictionaries."""

from __future__ import annotations

import copy

import pytest
from scene_fixtures import base_scene


@pytest.fixture
def scene_dict() -> dict:
    return copy.deepcopy(base_scene())
