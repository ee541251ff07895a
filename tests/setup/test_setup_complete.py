#!/usr/bin/python3
"""Setup is complete by construction: every program and Python module that Replan's scripts, launch files and tests
call comes from a Debian package that `./replan setup` installs.

"Installs" means a package of DEBIAN_PACKAGES in ./replan, a package apt installs along with them (their Depends and
Pre-Depends, recursively) or an Essential package (always on a Debian system). The calls are found in the sources, not
listed by hand:
  - shell (./replan, .ci/run, *.sh): the word in command position of every simple command;
  - Python: subprocess/os calls whose program is a literal, shutil.which() of a literal, `import`s, shebangs;
  - launch and rostest files: <node>/<test> of packages that are not this workspace's, literal launch-prefixes.
Each one is resolved on this machine (PATH, the ROS package path, /usr/bin/python3's import path) and its file is
looked up with `dpkg -S`. So a missing install step fails here on any machine, not only on a fresh one.
"""
import ast
import glob
import json
import os
import re
import shutil
import subprocess
import sys
import unittest
import xml.etree.ElementTree as ET

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SRC = os.path.join(ROOT, "catkin_ws", "src")
# ./replan puts Debian's directories first; resolve programs the way it runs them.
PATH = "/usr/bin:/bin:/usr/sbin:/sbin:" + os.environ.get("PATH", "")
# Words that run the rest of the command line as a command of its own.
WRAPPERS = {"exec", "env", "sudo", "command", "time", "nice", "timeout", "xargs", "nohup", "!"}
# sudo runs only for a user who is not root, who must have it set up already: setup cannot install it.
NOT_CHECKED = {"sudo"}
SHELL_KEYWORDS = {"if", "then", "else", "elif", "fi", "for", "while", "until", "do", "done", "case", "esac", "in",
                  "function", "select", "{", "}", "[[", "]]"}
SUBPROCESS_CALLS = {"run", "call", "check_call", "check_output", "Popen"}


def relative(path):
    return os.path.relpath(path, ROOT)


def read(path):
    with open(path) as f:
        return f.read()


def repo_files(*patterns):
    out = set()
    for pattern in patterns:
        out.update(p for p in glob.glob(os.path.join(ROOT, pattern), recursive=True) if os.path.isfile(p))
    skip = (os.path.join(ROOT, "catkin_ws", "build"), os.path.join(ROOT, "catkin_ws", "devel"), os.path.join(ROOT, "out"))
    return sorted(p for p in out if not p.startswith(skip))


def debian_packages():
    """The DEBIAN_PACKAGES array of ./replan."""
    text = read(os.path.join(ROOT, "replan"))
    m = re.search(r"^DEBIAN_PACKAGES=\((.*?)^\)", text, re.S | re.M)
    if not m:
        raise AssertionError("./replan has no DEBIAN_PACKAGES=( ... ) array")
    body = "\n".join(line.split("#", 1)[0] for line in m.group(1).splitlines())
    return set(body.split())


def installed_with(packages):
    """The packages apt installs for `packages` (Depends and Pre-Depends, recursively, over what this machine has
    installed: dpkg's status), plus those on every system (Essential, Priority: required; apt itself among them)."""
    out = subprocess.run(["dpkg-query", "-W", "-f", "${Package}\\t${Essential}\\t${Priority}\\t${Depends}, "
                          "${Pre-Depends}\\t${Provides}\\n"], capture_output=True, text=True, check=True).stdout
    depends, providers, closure = {}, {}, set(packages)
    for line in out.splitlines():
        name, essential, priority, deps, provides = (line.split("\t") + [""] * 5)[:5]
        # "a (>= 1) | b, c:any" -> a, b, c: any alternative may be what apt chose.
        depends[name] = {re.split(r"[\s:(]", d.strip())[0] for d in re.split(r"[,|]", deps) if d.strip()}
        for virtual in provides.split(","):
            if virtual.strip():
                providers.setdefault(re.split(r"[\s(]", virtual.strip())[0], set()).add(name)
        if essential == "yes" or priority == "required":
            closure.add(name)
    todo = list(closure)
    while todo:
        for dep in depends.get(todo.pop(), ()):
            for name in {dep} | providers.get(dep, set()):
                if name not in closure:
                    closure.add(name)
                    todo.append(name)
    return closure


_owners = {}


def path_variants(path):
    """`path` as given, resolved, and across the merged /usr (dpkg knows each file under one of these names)."""
    out = [path, os.path.realpath(path)]
    for p in list(out):
        for a, b in (("/usr/bin/", "/bin/"), ("/usr/sbin/", "/sbin/"), ("/usr/lib/", "/lib/")):
            if p.startswith(a):
                out.append(b + p[len(a):])
            elif p.startswith(b):
                out.append(a + p[len(b):])
    return list(dict.fromkeys(out))


def owner_packages(paths):
    """{path: the Debian package that installed it, or None}, from one `dpkg -S` over every variant of the paths."""
    todo = [p for p in dict.fromkeys(paths) if p not in _owners]
    if todo:
        variants = sorted({v for p in todo for v in path_variants(p)})
        out = subprocess.run(["dpkg", "-S"] + variants, capture_output=True, text=True).stdout
        owned = {}
        for line in out.splitlines():
            pkgs, _, path = line.partition(": ")
            if not pkgs.startswith("diversion by"):
                owned.setdefault(path.strip(), pkgs.split(",")[0].strip().split(":")[0])
        for p in todo:
            _owners[p] = next((owned[v] for v in path_variants(p) if v in owned), None)
    return {p: _owners[p] for p in paths}


# ---- finding the calls ----

def strip_heredocs(lines):
    """Shell lines without the bodies of here-documents (their text is another program's input)."""
    out, end = [], None
    for line in lines:
        if end is not None:
            if line.strip() == end:
                end = None
            out.append("")
            continue
        m = re.search(r"<<-?\s*['\"]?([A-Za-z0-9_]+)['\"]?", line)
        if m:
            end = m.group(1)
        out.append(line)
    return out


def command_texts(line):
    """The command text of a shell line, split into the top level and each $( ) substitution: quoted text and
    arithmetic are data, replaced by a placeholder word, so that only words the shell runs remain."""
    done, stack, i = [], [[]], 0  # stack of open command contexts, each a list of characters
    quote = None  # None, "'" or '"'
    depth_dq = []  # for each open $( ): the quote it was opened in
    while i < len(line):
        c = line[i]
        if quote == "'":
            if c == "'":
                quote = None
            i += 1
            continue
        if line.startswith("$((", i):
            close = line.find("))", i)
            stack[-1].append(" 0 ")
            i = len(line) if close < 0 else close + 2
            continue
        if line.startswith("$(", i) or (c == "`" and quote is None):
            depth_dq.append(quote)
            quote = None
            stack.append([])
            i += 2 if c == "$" else 1
            continue
        if c == ")" and quote is None and len(stack) > 1 and not _in_case_pattern(stack[-1]):
            done.append("".join(stack.pop()))
            quote = depth_dq.pop()
            stack[-1].append(" @ ")
            i += 1
            continue
        if c == "\\":
            i += 2
            continue
        if quote == '"':
            if c == '"':
                quote = None
                stack[-1].append("@")
            i += 1
            continue
        if c in "'\"":
            quote = c
            if c == "'":
                stack[-1].append("@")
            i += 1
            continue
        if c == "#" and (not stack[-1] or stack[-1][-1].isspace()):
            break
        stack[-1].append(c)
        i += 1
    return done + ["".join(s) for s in stack]


def _in_case_pattern(chars):
    return False


def function_bodies(lines):
    """(name, body) of the shell functions defined in `lines`, one-line functions included."""
    out = []
    for i, line in enumerate(lines):
        m = re.match(r"^\s*([A-Za-z_][A-Za-z0-9_]*)\s*\(\)\s*\{(.*)$", line)
        if not m:
            continue
        if m.group(2).rstrip().endswith("}"):
            out.append((m.group(1), m.group(2)))
            continue
        body = []
        for rest in lines[i + 1:]:
            if rest.startswith("}"):
                break
            body.append(rest)
        out.append((m.group(1), "\n".join(body)))
    return out


def shell_commands(path):
    """(command, line number) for the word in command position of each simple command of a shell script."""
    lines = strip_heredocs(read(path).splitlines())
    text = "\n".join(lines)
    functions = set(re.findall(r"^\s*([A-Za-z_][A-Za-z0-9_]*)\s*\(\)\s*\{", text, re.M))
    # A function that runs its arguments ("$@" in command position) is a wrapper, like sudo.
    wrappers = WRAPPERS | {name for name, body in function_bodies(lines)
                           if re.search(r'(^|[;{|&]|\bthen|\belse|\bdo)\s*"\$@"', body, re.M)}
    builtins = set(subprocess.run(["bash", "-c", "compgen -b; compgen -k"], capture_output=True,
                                  text=True).stdout.split())
    found, in_array = [], False
    for number, line in enumerate(lines, 1):
        if in_array:  # the words of a multi-line array are data
            in_array = ")" not in line
            continue
        if re.match(r"^\s*[A-Za-z_][A-Za-z0-9_]*=\((?!.*\))", line):
            in_array = True
            continue
        for text_part in command_texts(line):
            for segment in re.split(r"\|\||&&|[;|&(]", text_part):
                words = segment.split()
                while words and re.match(r"^[A-Za-z0-9_*.|-]*\)$", words[0]):  # a case pattern
                    words.pop(0)
                if words and words[0] in ("for", "select", "case"):
                    continue
                while words and (words[0] in SHELL_KEYWORDS or words[0] in wrappers or words[0].startswith("-")
                                 or re.match(r"^[A-Za-z_][A-Za-z0-9_]*(\[[^]]*\])?\+?=", words[0])):
                    if words[0] in WRAPPERS and words[0] not in builtins | SHELL_KEYWORDS | NOT_CHECKED:
                        found.append((words[0], number))  # env, timeout...: programs themselves
                    words.pop(0)
                if not words:
                    continue
                word = words[0]
                if not re.match(r"^[A-Za-z./][A-Za-z0-9_./+-]*$", word) or word in builtins or word in functions:
                    continue
                found.append((word, number))
    return found


def literal_string(node):
    return node.value if isinstance(node, ast.Constant) and isinstance(node.value, str) else None


def python_calls(path):
    """(program, line), (module, line) and the shebang interpreter of a Python file."""
    text = read(path)
    tree = ast.parse(text, path)
    programs, modules = [], []
    first = text.splitlines()[0] if text else ""
    if first.startswith("#!"):
        words = first[2:].split()
        programs.append((words[1] if words and os.path.basename(words[0]) == "env" and len(words) > 1 else words[0], 1))
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            modules += [(a.name.split(".")[0], node.lineno) for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            modules.append((node.module.split(".")[0], node.lineno))
        elif isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) and node.args:
            owner = node.func.value.id if isinstance(node.func.value, ast.Name) else None
            name = node.func.attr
            arg = node.args[0]
            program = None
            if (owner, name) in {("subprocess", n) for n in SUBPROCESS_CALLS} | {("os", "execvp"), ("os", "execlp")}:
                if isinstance(arg, (ast.List, ast.Tuple)) and arg.elts:
                    program = literal_string(arg.elts[0])
                elif literal_string(arg):
                    program = literal_string(arg).split()[0]
            elif (owner, name) in {("shutil", "which"), ("os", "system")} and literal_string(arg):
                program = literal_string(arg).split()[0]
            if program:
                programs.append((program, node.lineno))
    return programs, modules


def launch_calls(path):
    """(package, executable, line) of the nodes and tests of a launch or rostest file, and literal launch-prefixes."""
    nodes, prefixes = [], []
    text = read(path)
    for element in ET.fromstring(text).iter():
        if element.tag in ("node", "test") and element.get("pkg") and element.get("type"):
            nodes.append((element.get("pkg"), element.get("type")))
        prefix = element.get("launch-prefix")
        if prefix and "$(" not in prefix:
            prefixes.append(prefix.split()[0])
    return nodes, prefixes


def workspace_packages():
    return {os.path.basename(os.path.dirname(p)) for p in glob.glob(os.path.join(SRC, "*", "package.xml"))}


def find_ros_executable(package, executable):
    """The file of a ROS package's executable, through catkin's libexec search (what roslaunch does)."""
    try:
        import roslib.packages
        found = roslib.packages.find_node(package, executable)
    except Exception as e:  # a package rospack does not know
        return None, str(e)
    return (found[0], None) if found else (None, "no executable %s in package %s" % (executable, package))


class SetupComplete(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.packages = debian_packages()
        cls.closure = installed_with(cls.packages)

    def check_files(self, files, problems):
        """files: (what, path, where); each path must belong to a package that setup installs."""
        owners = owner_packages([path for _, path, _ in files])
        for what, path, where in files:
            self.check_owner(what, path, where, owners[path], problems)

    def check_owner(self, what, path, where, owner, problems):
        if owner is None:
            problems.append("%s (%s): %s belongs to no Debian package" % (what, where, path))
        elif owner not in self.closure:
            problems.append("%s (%s): %s comes from the Debian package '%s', which ./replan setup does not install; "
                            "add it to DEBIAN_PACKAGES" % (what, where, path, owner))

    def check_programs(self, calls, problems):
        files = []
        for program, where in calls:
            if "/" in program:
                path = os.path.join(ROOT, program)  # absolute, or a script of this repository
                path = path if os.path.exists(path) else None
            else:
                path = shutil.which(program, path=PATH)
            if path is None:
                problems.append("%s (%s): not installed on this machine; add the Debian package that provides it "
                                "to DEBIAN_PACKAGES" % (program, where))
            elif not os.path.realpath(path).startswith(ROOT):
                files.append((program, path, where))
        self.check_files(files, problems)

    def test_package_list_parses(self):
        self.assertGreater(len(self.packages), 20)
        self.assertTrue(self.packages <= self.closure)

    def test_shell_commands(self):
        calls = []
        for path in [os.path.join(ROOT, "replan"), os.path.join(ROOT, ".ci", "run")] + repo_files("**/*.sh"):
            calls += [(c, "%s:%d" % (relative(path), n)) for c, n in shell_commands(path)]
        self.assertTrue(any(c == "catkin_make" for c, _ in calls), "the scanner found no catkin_make in ./replan")
        problems = []
        self.check_programs(calls, problems)
        self.assertEqual(problems, [], "\n".join(problems))

    def test_python_programs(self):
        calls = []
        for path in repo_files("**/*.py"):
            calls += [(c, "%s:%d" % (relative(path), n)) for c, n in python_calls(path)[0]]
        self.assertTrue(any(c == "Xvfb" for c, _ in calls), "the scanner found no Xvfb call in the rviz test")
        problems = []
        self.check_programs(calls, problems)
        self.assertEqual(problems, [], "\n".join(problems))

    def test_python_modules(self):
        ours = {os.path.splitext(os.path.basename(p))[0] for p in repo_files("**/*.py")} | workspace_packages()
        first = {}  # module -> where it is first imported
        for path in repo_files("**/*.py"):
            for module, line in python_calls(path)[1]:
                if module not in ours and module not in sys.builtin_module_names:
                    first.setdefault(module, "%s:%d" % (relative(path), line))
        self.assertIn("yaml", first)
        # Resolve the modules as /usr/bin/python3 does (this interpreter may be another one), all in one process.
        r = subprocess.run(["/usr/bin/python3", "-c", "import importlib.util, json, sys\n"
                            "def origin(m):\n"
                            "    try:\n"
                            "        s = importlib.util.find_spec(m)\n"
                            "    except Exception:\n"
                            "        return ''\n"
                            "    return s.origin or '' if s else ''\n"
                            "print(json.dumps({m: origin(m) for m in sys.argv[1:]}))"] + sorted(first),
                           capture_output=True, text=True, check=True)
        origins = json.loads(r.stdout)
        problems, files = [], []
        for module, where in sorted(first.items()):
            origin = origins.get(module, "")
            if not origin:
                problems.append("import %s (%s): /usr/bin/python3 cannot import it; add its Debian package"
                                % (module, where))
            elif origin not in ("built-in", "frozen") and not os.path.realpath(origin).startswith(ROOT):
                files.append(("import " + module, origin, where))
        self.check_files(files, problems)
        self.assertEqual(problems, [], "\n".join(problems))

    def test_launch_nodes(self):
        ours = workspace_packages()
        problems, nodes = [], []
        for path in repo_files("**/*.launch", "**/*.test"):
            found, prefixes = launch_calls(path)
            nodes += [(p, t, relative(path)) for p, t in found]
            self.check_programs([(p, relative(path)) for p in prefixes], problems)
        external = sorted({(p, t, w) for p, t, w in nodes if p not in ours})
        self.assertTrue(any(p == "rviz" for p, _, _ in external), "the scanner found no rviz node")
        files = []
        for package, executable, where in external:
            path, why = find_ros_executable(package, executable)
            if path is None:
                problems.append("%s/%s (%s): %s; add its Debian package" % (package, executable, where, why))
            else:
                files.append(("%s/%s" % (package, executable), path, where))
        self.check_files(files, problems)
        self.assertEqual(problems, [], "\n".join(problems))


if __name__ == "__main__":
    if "--plain" in sys.argv:
        sys.argv.remove("--plain")
        unittest.main()
    import rosunit
    rosunit.unitrun("setup", "setup_complete", SetupComplete)
