"""The Python module against the command line: the same results for the same work, NumPy arrays
in and out, errors as exceptions with the program's messages, Ctrl-C."""

import json
import os
import re
import shutil
import signal
import threading
import time

import numpy as np
import pytest

import cagebench
from conftest import SOURCE, scene, untimed


def test_dumbbell_neck_equals_the_cli(cli):
    result = cagebench.necks(scene("dumbbell"))
    assert untimed(result.to_dict()) == untimed(cli.json("necks", scene("dumbbell")))
    (neck,) = result.necks
    assert neck.path.shape[1] == 3 and neck.path.dtype == np.float64
    assert neck.d == pytest.approx(0.0497, abs=1e-3)  # the balls' inscribed radius, about R


@pytest.fixture(scope="module")
def dumbbell(tmp_path_factory):
    """The dumbbell scene's object as arrays and as the OFF file the program wrote."""
    path = tmp_path_factory.mktemp("mesh") / "dumbbell.off"
    result = cagebench.object(scene("dumbbell"), out=str(path))
    assert result.mesh.V.dtype == np.float64 and result.mesh.F.dtype == np.int64
    return result.mesh, str(path)


def test_arrays_in_give_what_the_file_gives(cli, dumbbell):
    mesh, path = dumbbell
    V, F = mesh.V, mesh.F
    from_arrays = cagebench.necks((V, F), name="dumbbell")
    assert untimed(from_arrays.to_dict()) == untimed(cli.json("necks", path))
    # int32 faces and a trimesh-like object are accepted alike.
    class Trimeshish:
        vertices, faces = V, F.astype(np.int32)
    again = cagebench.necks(Trimeshish(), name="dumbbell")
    assert untimed(again.to_dict()) == untimed(from_arrays.to_dict())


def test_arrays_of_wrong_shape_or_dtype_raise_value_error(dumbbell):
    mesh, _ = dumbbell
    V, F = mesh.V, mesh.F
    cases = [
        ((V.astype(np.float32), F), r"V: expected dtype float64, got float32"),
        ((V[:, :2].copy(), F), r"V: expected an array of shape \(n, 3\), got shape \(\d+, 2\)"),
        ((V.ravel(), F), r"V: expected an array of shape \(n, 3\), got shape \(\d+,\)"),
        ((V, F.astype(np.float64)), r"F: expected an integer dtype"),
        ((V, F[:, :2].copy()), r"F: expected an array of shape \(m, 3\)"),
        ((V, np.vstack([F, [[0, 1, len(V)]]])), r"F: face \d+ names vertex \d+, but V has"),
    ]
    for arrays, message in cases:
        with pytest.raises(ValueError, match=message):
            cagebench.necks(arrays)
    bad = V.copy()
    bad[0, 0] = np.nan
    with pytest.raises(cagebench.InputError, match="not finite|NaN|nan"):
        cagebench.necks((bad, F))


def test_bad_input_raises_input_error_with_the_cli_message(cli):
    code, _, err = cli("necks", scene("dumbbell"), "--cell-size", "-1", check=False)
    assert code == 2
    with pytest.raises(cagebench.InputError) as raised:
        cagebench.necks(scene("dumbbell"), cell_size=-1)
    assert isinstance(raised.value, ValueError)
    assert "cagebench: " + str(raised.value) == err.strip()
    with pytest.raises(cagebench.InputError, match="no-such.off"):
        cagebench.loops("no-such.off")


def test_arrays_round_trip_to_a_certified_loop(dumbbell):
    """trimesh-style (V, F) in, a caging loop out, certified again from the arrays."""
    mesh, _ = dumbbell
    loops = cagebench.loops((mesh.V, mesh.F))
    assert loops.caged == ["caged"]
    loop = loops.loop(0)
    assert all(t.shape[1] == 3 for t in loop.tools)
    necks = cagebench.necks((mesh.V, mesh.F))
    verdict = cagebench.verify((mesh.V, mesh.F), loop=loops, neck=necks)
    assert verdict.caged and verdict.verdict == "caged"
    # The loop goes around the bar: it links the neck's path once.
    assert abs(verdict.to_dict()["lk"]) == 1


def test_ctrl_c_stops_a_long_call():
    # A planner budget far longer than the test: only the interrupt ends it in time.
    timer = threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        cagebench.plan(scene("dumbbell"), runs=50, states=10**7, time=600, no_control=True)
    assert time.monotonic() - start < 10
    timer.cancel()


def test_long_calls_release_the_gil():
    ticks = []
    stop = threading.Event()

    def tick():
        while not stop.is_set():
            ticks.append(1)
            time.sleep(0.01)

    t = threading.Thread(target=tick)
    t.start()
    cagebench.necks(scene("dumbbell"))
    stop.set()
    t.join()
    assert len(ticks) > 5


# --- every command of the program has a Python counterpart giving the same result -------------


def program_commands(cli):
    _, out, _ = cli("--help")
    section = out.split("SUBCOMMANDS:")[-1]
    return re.findall(r"^\s{2}(\w+)\s", section, re.M)


def same_json(a, b, *paths):
    """a == b without measured times, once each pair of output paths is renamed alike."""
    ta, tb = json.dumps(untimed(a), sort_keys=True), json.dumps(untimed(b), sort_keys=True)
    for pa, pb in paths:
        ta, tb = ta.replace(json.dumps(pa)[1:-1], "OUT"), tb.replace(json.dumps(pb)[1:-1], "OUT")
    return json.loads(ta) == json.loads(tb)


TINY_SUITE = {"name": "tiny", "scenes": ["dumbbell.json"], "stages": ["features", "loops"]}


def test_every_command_has_a_python_counterpart_with_the_same_result(cli, dumbbell, tmp_path):
    mesh, off = dumbbell
    dumb = scene("dumbbell")
    checked = {}

    def compare(name, py, cli_args, *paths):
        assert same_json(py.to_dict(), cli.json(*cli_args), *paths), name
        checked[name] = True

    compare("info", cagebench.info(off), ["info", off])
    compare("object", cagebench.object(dumb), ["object", dumb])
    compare("necks", cagebench.necks(off), ["necks", off])
    compare("forks", cagebench.forks(scene("table")), ["forks", scene("table")])
    compare("loops", cagebench.loops(off), ["loops", off])
    torus = scene("torus")
    compare("handles", cagebench.handles(torus), ["handles", torus])
    assert cagebench.handles(torus).genus == 1
    necks_file = tmp_path / "necks.json"
    necks_file.write_text(json.dumps(cli.json("necks", off)))
    loops_file = tmp_path / "loops.json"
    loops_file.write_text(json.dumps(cli.json("loops", off)))
    compare("verify", cagebench.verify(off, loop=str(loops_file), neck=str(necks_file)),
            ["verify", "--mesh", off, "--loop", loops_file, "--neck", necks_file])
    a, b = str(tmp_path / "a.png"), str(tmp_path / "b.png")
    compare("render", cagebench.render(off, a, loop=str(loops_file), width=96, height=64),
            ["render", off, "--out", b, "--loop", loops_file, "--width", 96, "--height", 64], (a, b))
    assert open(a, "rb").read() == open(b, "rb").read()
    compare("gripper", cagebench.gripper(), ["gripper"])
    compare("synth", cagebench.synth(dumb), ["synth", dumb])
    compare("escape", cagebench.escape(dumb, trials=1, sim_time=0.1, no_control=True),
            ["escape", dumb, "--trials", 1, "--sim-time", 0.1, "--no-control"])
    compare("plan", cagebench.plan(dumb, runs=1, states=3000, no_control=True),
            ["plan", dumb, "--runs", 1, "--states", 3000, "--no-control"])

    suite_file = tmp_path / "tiny.suite.json"
    suite_file.write_text(json.dumps(TINY_SUITE))
    shutil.copy(dumb, tmp_path / "dumbbell.json")
    da, db = str(tmp_path / "suite-a"), str(tmp_path / "suite-b")
    py_suite = cagebench.suite(str(suite_file), da, quiet=True)
    cli("suite", suite_file, "--out", db, "--quiet")
    with open(os.path.join(db, "results.json")) as f:
        assert same_json(py_suite.to_dict(), json.load(f))
    checked["suite"] = True
    py_table = cagebench.table(da)
    cli("table", db)
    with open(os.path.join(db, "results.json")) as f:
        assert same_json(py_table.to_dict(), json.load(f))
    checked["table"] = True
    for d in (da, db):
        assert os.path.isfile(os.path.join(d, "index.html"))

    ha, hb = str(tmp_path / "a.html"), str(tmp_path / "b.html")
    result_file = os.path.join(da, "scenes", "dumbbell.json")
    compare("view", cagebench.view(result_file, ha), ["view", result_file, "--out", hb], (ha, hb))
    assert open(ha, "rb").read() == open(hb, "rb").read()

    commands = program_commands(cli)
    assert set(commands) == {name for name, _ in cagebench.commands()}
    assert len(commands) >= 14
    for name in commands:
        assert callable(getattr(cagebench, name)), name
        assert checked.get(name), f"{name}: no comparison with the command line"


def page_data(path):
    text = open(path).read()
    found = re.search(r'id="cagebench-data">(.*?)</script>', text, re.S)
    assert found, path
    return json.loads(found.group(1).replace("<\\/", "</"))


def test_a_suite_folder_gets_a_page_of_every_scene(tmp_path, cli):
    suite = {"name": "two", "scenes": ["dumbbell.json", "torus.json"],
             "stages": ["features", "loops"]}
    for name in ("dumbbell", "torus"):
        shutil.copy(scene(name), tmp_path / f"{name}.json")
    (tmp_path / "two.suite.json").write_text(json.dumps(suite))
    out = tmp_path / "out"
    cli("suite", tmp_path / "two.suite.json", "--out", out, "--quiet")
    data = page_data(out / "index.html")
    assert [s["name"] for s in data["scenes"]] == ["dumbbell", "torus"]
    dumbbell, torus = data["scenes"]
    assert dumbbell["object"]["vertices"] and torus["object"]["vertices"]
    assert len(dumbbell["loops"]) == 1 and dumbbell["headline"].startswith("loop verdict caged")
    assert [p["layer"] for p in dumbbell["paths"]] == ["features"]  # the neck
    assert not torus["loops"]  # no neck, no loop
    assert os.path.getsize(out / "three.cjs.js") > 100000
    html = open(out / "index.html").read()
    assert "<h2>Necks</h2>" in html and '<script src="three.cjs.js">' in html
    # table rewrites the page: removed, it comes back the same.
    before = open(out / "index.html", "rb").read()
    os.remove(out / "index.html")
    cli("table", out)
    assert open(out / "index.html", "rb").read() == before


def test_view_refuses_bad_input_and_writes_nothing(tmp_path, cli):
    necks_file = tmp_path / "necks.json"
    necks_file.write_text(json.dumps(cli.json("necks", scene("dumbbell"))))
    page = tmp_path / "page.html"
    for args, message in (
        ([necks_file, "--out", tmp_path / "page.htm"], "--out: the page must end in .html"),
        ([necks_file, "--out", page], "names no scene file; give the object with --object"),
        ([scene("dumbbell"), "--out", page, "--object", scene("dumbbell")],
         "not a result the viewer shows"),
    ):
        code, out, err = cli("view", *args, check=False)
        assert code == 2 and message in err and err.count("\n") == 1, err
        assert not page.exists() and not (tmp_path / "three.cjs.js").exists()
    ok = cagebench.view(str(necks_file), str(page), object=scene("dumbbell"))
    (drawn,) = ok.to_dict()["scenes"]
    assert drawn["paths"] == 1 and drawn["object_faces"] > 0
    assert page_data(page)["scenes"][0]["name"] == "dumbbell"


def test_view_of_a_plan_shows_the_escape_path(tmp_path):
    plan = cagebench.plan(scene("dumbbell"), runs=1, states=3000)
    assert plan.to_dict()["opened"]["escapes"] == 1  # the opened gripper lets the object go
    result = cagebench.view(plan, str(tmp_path / "plan.html"), object=scene("dumbbell"))
    (drawn,) = result.to_dict()["scenes"]
    assert drawn["escape_copies"] >= 1
    (page,) = page_data(tmp_path / "plan.html")["scenes"]
    assert [p["layer"] for p in page["paths"]] == ["escape"] and page["copies"]


def test_view_draws_each_hand_as_its_scene_describes_it(tmp_path):
    # The packaged PR2 (read from its URDF) and a hand described in URDF are drawn with their
    # visual meshes, at the poses their own synthesis found; the PR2's box-only JSON description
    # is drawn as its link boxes.
    box_pr2 = os.path.join(SOURCE, "robots", "pr2_gripper.json")
    for name, gripper, boxes, meshes in (("dumbbell", None, False, True),
                                         ("dumbbell", box_pr2, True, False),
                                         ("dumbbell_parallel_jaw", None, False, True)):
        cage = cagebench.synth(scene(name))
        assert cage.caged, name
        page_file = str(tmp_path / (name + ("_boxes" if gripper else "") + ".html"))
        extra = {"gripper": gripper} if gripper else {}
        result = cagebench.view(cage, page_file, object=scene(name), **extra)
        (drawn,) = result.to_dict()["scenes"]
        assert (drawn["boxes"] > 0) == boxes and (drawn["meshes"] > 0) == meshes, (name, drawn)
        (page,) = page_data(page_file)["scenes"]
        assert (len(page["meshes"]) > 0) == meshes, name


def test_suite_page_shows_scenes_defined_inside_the_suite_file(tmp_path):
    suite_file = tmp_path / "inline.suite.json"
    suite_file.write_text(json.dumps({
        "name": "inline",
        "scenes": [{"name": "inline_dumbbell", "object": {"recipe": "dumbbell"},
                    "features": {"find": ["necks"]}}],
        "stages": ["features"]}))
    out = tmp_path / "out"
    cagebench.suite(str(suite_file), str(out), quiet=True)
    (page,) = page_data(out / "index.html")["scenes"]
    assert page["name"] == "inline_dumbbell"
    assert page["object"] and not page["note"], page["note"]
