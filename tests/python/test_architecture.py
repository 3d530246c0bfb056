"""The package's layering (docs/contributing.md): errors live in one module,
the batch pool knows neither the command line nor kerf.batch, and the
regions sit above curves and shapely input -- what scripts/check-cycles
enforces, seen from a user's side: the old names still work."""

import pickle

import kerf
import kerf.batch
import kerf.cli
import kerf.io
import kerf.pool
import kerf.regions
from kerf import _errors


def test_format_error_is_one_class_with_the_other_errors():
    assert kerf.FormatError is _errors.FormatError is kerf.io.FormatError
    from kerf.dxf import DXFError
    from kerf.svg import SVGError

    assert issubclass(SVGError, kerf.FormatError) and issubclass(DXFError, kerf.FormatError)
    assert issubclass(kerf.FormatError, ValueError)


def test_the_regions_module_is_what_the_package_exports():
    assert kerf.offset_region is kerf.regions.offset_region
    assert kerf.fill_region is kerf.regions.fill_region
    assert kerf.Loops is kerf.regions.Loops
    assert kerf.FILL_RULES == ("nonzero", "evenodd")


def test_the_batch_workers_pickle_for_process_pools():
    # the CLI hands kerf.pool its own worker; both must travel to processes
    for worker in (kerf.cli.run_one, kerf.batch.offset_argv):
        assert pickle.loads(pickle.dumps(worker)) is worker
    assert kerf.batch.FileResult is kerf.pool.FileResult


def test_run_one_reports_a_bad_file_as_its_status(tmp_path):
    bad = tmp_path / "bad.svg"
    bad.write_text("<svg")
    r = kerf.cli.run_one(str(bad), str(tmp_path / "out.svg"), ["-d", "1"])
    assert r.status == 2 and not r.ok
    assert "bad.svg" in r.report
    assert not (tmp_path / "out.svg").exists()
