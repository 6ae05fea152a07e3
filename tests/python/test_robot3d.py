"""The Python module robot3d against the C++ library and analytic references (docs/python.md).

Run by ctest (python_robot3d) from the repository root with PYTHONPATH=build/python and
EVOROF_BIN=build/bin; by hand: PYTHONPATH=build/python /usr/bin/python3 -m pytest tests/python
"""
import json
import math
import os
import subprocess

import numpy as np
import pytest

import robot3d

CATERPILLAR = "morphologies/caterpillar.urdf"
BIN = os.environ.get("EVOROF_BIN", "build/bin")

# a 1 kg ball of radius 0.1 m: free fall and rest on the ground are analytic
BALL = """<robot name='ball'><link name='a'><inertial><mass value='1'/>
<inertia ixx='0.004' iyy='0.004' izz='0.004'/></inertial>
<collision><geometry><sphere radius='0.1'/></geometry></collision></link></robot>"""


@pytest.fixture
def ball(tmp_path):
    path = tmp_path / "ball.urdf"
    path.write_text(BALL)
    return str(path)


def test_check_is_robot3d_check():
    # the dict is the last line of `robot3d check`, value for value
    out = subprocess.run([f"{BIN}/robot3d", "check", CATERPILLAR], check=True,
                         capture_output=True, text=True).stdout
    assert robot3d.check(CATERPILLAR) == json.loads(out.strip().splitlines()[-1])


def test_model_names_and_mass():
    model = robot3d.Model(CATERPILLAR)
    summary = robot3d.check(CATERPILLAR)
    assert len(model.joints) == summary["joints"] == 5
    assert len(model.modules) == summary["modules"]
    assert len(model.ir_sensors) == summary["ir_sensors"]
    assert model.mass == pytest.approx(summary["total_mass"])


def test_arrays_have_the_documented_shapes():
    world = robot3d.World(CATERPILLAR, seed=1)
    world.step(10)
    joints, modules = 5, 5
    assert world.joint_positions().shape == (joints,)
    assert world.joint_velocities().shape == (joints,)
    poses = world.module_poses()
    assert poses.shape == (modules, 7) and poses.dtype == np.float64
    # unit quaternions w x y z
    np.testing.assert_allclose(np.linalg.norm(poses[:, 3:], axis=1), 1.0, atol=1e-9)
    imu = world.imu()
    assert imu["orientation"].shape == (modules, 4)
    assert imu["angular_velocity"].shape == (modules, 3)
    assert imu["linear_velocity"].shape == (modules, 3)
    # the IMU's orientation is the module's main link frame, as its pose
    np.testing.assert_allclose(np.abs(np.sum(imu["orientation"] * poses[:, 3:], axis=1)), 1.0,
                               atol=1e-9)
    assert world.touch().shape == (modules,) and world.touch().dtype == np.bool_
    assert world.ir().shape == (20,)
    assert world.center_of_mass().shape == (3,)
    assert world.time == pytest.approx(10 * 0.005)


def test_free_fall_and_rest_are_analytic(ball):
    # dropped from 1 m: z(t) = z0 - g t^2 / 2 until it lands, then it rests at its radius
    world = robot3d.World(ball, positions=[[0.0, 0.0, 1.0]], dt=0.001)
    world.step(200)
    t = world.time
    assert world.center_of_mass()[2] == pytest.approx(1.0 - 9.81 * t * t / 2, abs=2e-3)
    assert world.imu()["linear_velocity"][0, 2] == pytest.approx(-9.81 * t, abs=1e-2)
    world.step(3000)
    assert world.center_of_mass()[2] == pytest.approx(0.1, abs=2e-3)
    assert world.touch()[0]


def test_servo_reaches_its_target():
    world = robot3d.World(CATERPILLAR)
    targets = np.array([0.3, -0.3, 0.2, -0.2, 0.1])
    world.set_joint_targets(targets)
    world.step(400)  # 2 s
    np.testing.assert_allclose(world.joint_positions(), targets, atol=0.02)


def test_step_n_is_n_steps_and_the_seed_fixes_the_trajectory():
    a, b = robot3d.World(CATERPILLAR, seed=4), robot3d.World(CATERPILLAR, seed=4)
    targets = np.array([0.5, -0.5, 0.5, -0.5, 0.5])
    a.set_joint_targets(targets)
    b.set_joint_targets(targets)
    a.step(100)
    for _ in range(100):
        b.step()
    assert a.steps == b.steps == 100
    np.testing.assert_array_equal(a.module_poses(), b.module_poses())
    a.reset()
    assert a.time == 0 and a.steps == 0


def test_messages_reach_the_neighbours():
    world = robot3d.World(CATERPILLAR)
    world.broadcast(1, np.array([0.5, 1.0, 2.0, 3.0]))
    world.begin_tick()
    inbox = world.inbox(0)
    assert inbox.shape == (1, 5)
    np.testing.assert_array_equal(inbox[0], [1, 0.5, 1.0, 2.0, 3.0])
    assert world.inbox(2).shape == (1, 5)  # the other neighbour of module 1
    assert world.inbox(4).shape == (0, 5)


def test_several_robots():
    # by default as `robot3d run` puts them: side by side along -y, 0.5 m long each, 0.2 m apart
    side_by_side = robot3d.World([CATERPILLAR, CATERPILLAR])
    assert side_by_side.center_of_mass(1)[1] - side_by_side.center_of_mass(0)[1] == \
        pytest.approx(-0.7, abs=1e-6)
    world = robot3d.World([CATERPILLAR, CATERPILLAR], positions=[[0, 0], [0, 1]])
    assert world.robots == 2
    world.step(5)
    assert world.center_of_mass(1)[1] == pytest.approx(1.0, abs=0.05)
    with pytest.raises(robot3d.Error, match="robot 2"):
        world.joint_positions(2)


def test_render_and_video(tmp_path):
    world = robot3d.World(CATERPILLAR)
    frame = world.render(64, 48)
    assert frame.shape == (48, 64, 3) and frame.dtype == np.uint8
    assert frame.std() > 1  # the organism and the ground, not one colour
    path = tmp_path / "cat.mp4"
    with robot3d.Video(str(path), 64, 48, fps=10) as video:
        for _ in range(3):
            world.step(20)
            video.write(world.render(64, 48))
    assert path.stat().st_size > 0


@pytest.mark.parametrize("call, message", [
    (lambda w: w.set_joint_targets(np.zeros(3)),
     "caterpillar.urdf: joint targets: expected an array of shape (5,), one per joint, got shape (3,)"),
    (lambda w: w.set_joint_targets(np.zeros((5, 1))), "got shape (5, 1)"),
    (lambda w: w.set_joint_targets(np.array([0, 0, math.nan, 0, 0])),
     "caterpillar.urdf: joint targets: non-finite value for joint 'm2_hinge'"),
    (lambda w: w.set_joint_velocities(np.full(5, math.inf)), "non-finite value for joint 'm0_hinge'"),
    (lambda w: w.set_wheel_speeds(1.0, 1.0), "the robot has no drive wheels"),
    (lambda w: w.step(-1), "step(): n: the step count must be >= 0"),
    (lambda w: w.render(4, 4), "render() size"),
    (lambda w: w.broadcast(0, np.zeros(2)), "expected an array of shape (4,), got shape (2,)"),
])
def test_bad_input_is_one_line_error(call, message):
    world = robot3d.World(CATERPILLAR)
    with pytest.raises(robot3d.Error) as error:
        call(world)
    assert message in str(error.value)
    assert "\n" not in str(error.value)
    assert not world.diverged  # a refused command changes nothing


def test_bad_files_are_errors(tmp_path):
    with pytest.raises(robot3d.Error, match="^missing.urdf: no such file$"):
        robot3d.World("missing.urdf")
    with pytest.raises(robot3d.Error, match="missing.arena"):
        robot3d.World(CATERPILLAR, arena="missing.arena")
    broken = tmp_path / "broken.urdf"
    broken.write_text("<robot name='x'><link name='a'>")
    with pytest.raises(robot3d.Error, match=r"broken.urdf:1"):
        robot3d.check(str(broken))
    with pytest.raises(robot3d.Error, match="engine"):
        robot3d.World(CATERPILLAR, engine="bullet")


def test_urdf_warnings_are_python_warnings(tmp_path):
    path = tmp_path / "odd.urdf"
    path.write_text(BALL.replace("<link name='a'>", "<link name='a' colour='red'>"))
    with pytest.warns(UserWarning, match="odd.urdf:1: link 'a'"):
        robot3d.Model(str(path))
    with pytest.raises(robot3d.Error, match="odd.urdf"):
        robot3d.Model(str(path), strict=True)


def test_ctrl_c_stops_a_long_step():
    # the loop gives the GIL back every 10,000 steps: a KeyboardInterrupt, the world kept
    import signal
    import threading
    world = robot3d.World(CATERPILLAR)
    threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT)).start()
    with pytest.raises(KeyboardInterrupt):
        world.step(10 ** 9)
    assert 0 < world.steps < 10 ** 9 and world.steps % 10000 == 0
    world.step(5)
    assert world.steps % 10000 == 5
