"""The package's manners as Python code expects them: docstrings at run
time, the exception types, defaults, repr, the version."""

import ast
import errno
import pathlib
import pickle

import pytest

import croc

ROOT = pathlib.Path(__file__).resolve().parents[2]
STUB = ROOT / "croc-py" / "python" / "croc" / "__init__.pyi"

# Slot wrappers whose run-time docstring is CPython's own and cannot be set
# from Rust: what the stub says of them, the class docstring says too.
SLOTS = {"__new__", "__eq__", "__len__", "__getitem__", "__iter__", "__next__"}


def _stub_docstrings():
    """(dotted name, docstring or None) of every function, property and
    class the stub declares (the first of a set of overloads)."""
    out = []

    def walk(body, prefix):
        seen = set()
        for node in body:
            if isinstance(node, (ast.FunctionDef, ast.ClassDef)) and node.name not in seen:
                seen.add(node.name)
                out.append((prefix + node.name, ast.get_docstring(node)))
                if isinstance(node, ast.ClassDef):
                    walk(node.body, prefix + node.name + ".")

    walk(ast.parse(STUB.read_text()).body, "")
    return out


def _runtime(name):
    obj = croc
    for part in name.split("."):
        owner, obj = obj, getattr(obj, part)
        # A property's docstring is its getter's; a staticmethod's its function's.
        raw = vars(owner).get(part) if isinstance(owner, type) else None
        if isinstance(raw, property):
            obj = raw
    return obj


def _words(text):
    return " ".join((text or "").split())


def test_the_stub_declares_names_the_module_documents():
    names = [n for n, _ in _stub_docstrings()]
    assert "Scenario.replace" in names and "solve_all" in names and len(names) > 50


@pytest.mark.parametrize("name", [n for n, _ in _stub_docstrings() if n.rsplit(".", 1)[-1] not in SLOTS])
def test_run_time_docstrings_are_the_stubs(name):
    stub = dict(_stub_docstrings())[name]
    runtime = _runtime(name).__doc__
    if stub is None:
        # Documented at run time (help()), or nowhere: then nowhere needs it.
        return
    assert _words(runtime) == _words(stub), f"{name}: the docstrings differ"


def test_every_public_name_has_a_docstring_at_run_time():
    missing = [
        n
        for n, _ in _stub_docstrings()
        if not n.rsplit(".", 1)[-1].startswith("_") and not _words(_runtime(n).__doc__)
    ]
    assert missing == []


def test_the_version_is_the_distributions():
    from importlib.metadata import version

    assert croc.__version__ == version("croc-centroidal")


def test_a_missing_file_is_file_not_found_and_a_scenario_error(tmp_path):
    missing = tmp_path / "missing.toml"
    with pytest.raises(FileNotFoundError) as e:
        croc.Scenario.load(missing)
    assert isinstance(e.value, croc.ScenarioError) and isinstance(e.value, croc.ScenarioFileNotFoundError)
    assert e.value.errno == errno.ENOENT and e.value.filename == str(missing)
    assert e.value.field == str(missing)
    # A directory is not a missing file: a ScenarioError naming it.
    with pytest.raises(croc.ScenarioError) as d:
        croc.Scenario.load(tmp_path)
    assert not isinstance(d.value, FileNotFoundError) and d.value.field == str(tmp_path)


def test_a_dict_may_leave_the_schema_out():
    table = croc.Scenario().to_dict()
    del table["schema"]
    s = croc.Scenario.from_dict(table)
    assert s == croc.Scenario()
    # Written out, it states the version it was read as, so the text reads
    # back as the command reads files (and pickles).
    assert s.to_dict()["schema"] == 1
    assert croc.Scenario.from_json(s.to_json()) == s
    assert pickle.loads(pickle.dumps(s)) == s
    assert croc.Scenario(**table) == s
    # A version given is still checked.
    with pytest.raises(croc.ScenarioError) as e:
        croc.Scenario.from_dict({**table, "schema": 2})
    assert e.value.field == "schema"


def test_the_default_scenarios_repr_names_no_path_the_user_lacks():
    r = repr(croc.Scenario())
    assert "scenarios/" not in r and ".toml" not in r
    assert r.startswith("Scenario(<the shipped walking step>, transition")
    loaded = croc.Scenario.load(ROOT / "croc-cli" / "scenarios" / "walking_step.toml")
    assert "walking_step.toml" in repr(loaded)
