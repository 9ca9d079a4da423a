"""Every example in the module's docstrings runs and prints what it shows (run in the
repository root, where the vehicle paths are). Each docstring stands alone."""

import doctest
import inspect

import pytest

import evsim


def documented():
    """(name, docstring) of the module, its functions, classes, methods and properties."""
    found = [("evsim", evsim.__doc__)]
    for name, obj in vars(evsim).items():
        if name.startswith("_") or not (inspect.isclass(obj) or callable(obj)):
            continue
        found.append((f"evsim.{name}", obj.__doc__))
        if inspect.isclass(obj) and obj.__module__ == "evsim":
            for attr, member in vars(obj).items():
                if not attr.startswith("_"):
                    found.append((f"evsim.{name}.{attr}", member.__doc__))
    return found


EXAMPLES = [(n, d) for n, d in documented() if d and ">>>" in d]


def test_every_public_name_has_a_docstring():
    missing = [n for n, d in documented() if not (d and d.strip())]
    assert missing == []


def test_the_examples_cover_the_main_calls():
    names = {n for n, _ in EXAMPLES}
    for needed in ("evsim.run", "evsim.run_paper", "evsim.run_many", "evsim.sweep", "evsim.Vehicle", "evsim.Cycle"):
        assert needed in names


@pytest.mark.parametrize("name, doc", EXAMPLES, ids=[n for n, _ in EXAMPLES])
def test_docstring_examples(name, doc):
    parser = doctest.DocTestParser()
    test = parser.get_doctest(doc, {"evsim": evsim}, name, None, 0)
    flags = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE
    runner = doctest.DocTestRunner(optionflags=flags)
    out = []
    runner.run(test, out=out.append)
    assert runner.failures == 0, "".join(out)
