#!/usr/bin/python3
"""Prints a robot's URDF for the robot_description parameter, or with --config-path its robot config's path.

The robot is a name (replan_description/config/<name>.yaml) or a robot config path (containing '/' or ending in
.yaml), the rule of replan_core's resolveRobotConfigPath(). The URDF printed is the config's, with
- the sole frames the config adds (legs.<side>.sole_frame: {name, parent, xyz, rpy}) as fixed links, named and placed
  as replan_core's RobotModel::addFixedFrame() places them, so that tf has them too;
- package://<pkg>/ URIs of packages that ROS's package path does not hold (a third-party model unpacked without a
  package.xml, as ./replan setup installs JVRC-1) as file:// paths, from the URDF's nearest ancestor folder <pkg>.

    robot_description.py jvrc1 > jvrc1_for_rviz.urdf
    <param name="robot_description" command="$(find replan_description)/scripts/robot_description.py $(arg robot)"/>
"""
import os
import re
import sys

import rospkg
import yaml

DESCRIPTION = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def config_path(name_or_path):
    if "/" in name_or_path or name_or_path.endswith(".yaml"):
        return os.path.abspath(name_or_path)
    return os.path.join(DESCRIPTION, "config", name_or_path + ".yaml")


def package_folder(package, urdf_dir, rospack):
    """"ros" for a package on ROS's package path (its URIs stay), else the URDF's ancestor folder named so, or None."""
    try:
        rospack.get_path(package)
        return "ros"
    except rospkg.ResourceNotFound:
        pass
    folder = urdf_dir
    while folder not in ("", "/"):
        if os.path.basename(folder) == package:
            return folder
        folder = os.path.dirname(folder)
    return None


def sole_frames(config):
    out = ""
    for side in ("left", "right"):
        frame = config["legs"][side]["sole_frame"]
        if not isinstance(frame, dict):
            continue
        xyz = " ".join(str(float(v)) for v in frame.get("xyz", [0, 0, 0]))
        rpy = " ".join(str(float(v)) for v in frame.get("rpy", [0, 0, 0]))
        out += ('  <link name="{n}"/>\n  <joint name="{n}_fixed" type="fixed">\n    <parent link="{p}"/>\n'
                '    <child link="{n}"/>\n    <origin xyz="{xyz}" rpy="{rpy}"/>\n  </joint>\n').format(
                    n=frame["name"], p=frame["parent"], xyz=xyz, rpy=rpy)
    return out


def urdf_text(path):
    with open(path) as f:
        config = yaml.safe_load(f)
    urdf_path = config["urdf"]
    if not os.path.isabs(urdf_path):
        urdf_path = os.path.normpath(os.path.join(os.path.dirname(path), urdf_path))
    with open(urdf_path) as f:
        text = f.read()
    urdf_dir = os.path.dirname(urdf_path)
    rospack = rospkg.RosPack()
    folders = {}

    def resolve(m):
        package = m.group(1)
        if package not in folders:
            folders[package] = package_folder(package, urdf_dir, rospack)
        folder = folders[package]
        if folder is None or folder == "ros":
            return m.group(0)
        return "file://" + os.path.join(folder, m.group(2))

    text = re.sub(r'package://([^/"\']+)/([^"\']*)', resolve, text)
    end = text.rfind("</robot>")
    if end < 0:
        raise SystemExit("robot_description: %s has no </robot>" % urdf_path)
    return text[:end] + sole_frames(config) + text[end:]


def main():
    args = sys.argv[1:]
    args = [a for a in args if not a.startswith("__")]  # roslaunch's remapping arguments
    if len(args) == 2 and args[0] == "--config-path":
        sys.stdout.write(config_path(args[1]))
    elif len(args) == 1:
        sys.stdout.write(urdf_text(config_path(args[0])))
    else:
        raise SystemExit("usage: robot_description.py [--config-path] ROBOT")


if __name__ == "__main__":
    main()
