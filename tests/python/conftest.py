"""Test order: the Monte-Carlo sweep's tests (two Dask worker processes, both cores) run last.

In tests/run the Python suite runs beside golden, memcheck and the fuzz job, which end first; a
suite that ended with tests of one process each (test_system.py, which sorts after test_sweep.py)
left a core idle for its last tests (docs/performance.md, "Where the cores idle"). The sort is
stable, so each module's tests keep their order and its module-scoped fixtures are set up once."""


def pytest_collection_modifyitems(items):
    items.sort(key=lambda item: item.module.__name__ == "test_sweep")
