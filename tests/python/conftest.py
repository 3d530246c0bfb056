import os
import pathlib

import pytest

DATA = pathlib.Path(__file__).resolve().parents[1] / "data"


@pytest.fixture
def data():
    return DATA


def pytest_report_header(config):
    return f"kerf golden data: {os.path.relpath(DATA)}"
