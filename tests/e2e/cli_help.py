#!/usr/bin/python3
"""Every command of the `wheelset` program answers --help (exit 0) with an example and its exit
codes, and names every option the command accepts. The accepted options are read from the
program itself, not from a list kept here: an unknown option is refused with the command's
whole option set ("option is one of --a --b ..."), which is built from the same sets as the
command's parser. Usage: cli_help.py PATH_TO_WHEELSET"""
import re
import subprocess
import sys
import unittest

WHEELSET = sys.argv.pop(1) if len(sys.argv) > 1 else "build/clients/cli/wheelset"
UNKNOWN = "--zz-no-such-option"
# Commands whose options are parsed after a sub-command word: the words that reach the parser.
SUBCOMMAND_PROBES = {"job": [["list"], ["get", "1"]]}
# Commands whose --help names the case fields a --variable accepts and points to `wheelset outputs`.
DESIGN_COMMANDS = {"study", "optimise"}


def run(*args):
    return subprocess.run([WHEELSET, *args], capture_output=True, text=True, timeout=60)


def commands():
    p = run("--help")
    assert p.returncode == 0, p.stderr
    lines = p.stdout.split("commands:\n", 1)[1].splitlines()
    names = []
    for line in lines:
        if not line.startswith(" "):
            break  # the end of the list ("common options: ...")
        m = re.match(r"^  ([a-z][a-z-]*)\s", line)
        if m:  # else the continuation of the line above
            names.append(m.group(1))
    return names


def accepted_options(command):
    """The options and flags the command's parser takes, from its refusal of an unknown one."""
    options = set()
    for words in SUBCOMMAND_PROBES.get(command, [[]]):
        p = run(command, *words, UNKNOWN, "1")
        m = re.search(r"option is one of((?: --[a-z0-9-]+)+)", p.stderr)
        assert p.returncode == 2 and m, f"{command} {words}: exit {p.returncode}, stderr: {p.stderr}"
        options |= set(m.group(1).split())
    return options


def names_option(text, option):
    return re.search(re.escape(option) + r"(?![a-z0-9-])", text) is not None


class EveryCommandHelp(unittest.TestCase):
    def test_the_command_list_is_read(self):
        self.assertGreaterEqual(len(commands()), 18)

    def test_help_exits_0_with_an_example_and_the_exit_codes(self):
        for c in commands():
            with self.subTest(command=c):
                p = run(c, "--help")
                self.assertEqual(p.returncode, 0, p.stderr)
                text = p.stdout.lower()
                self.assertIn("example", text)
                self.assertIn("exit codes", text)
                self.assertIn(f"wheelset {c}", p.stdout)  # the usage line and the example run it

    def test_help_names_every_option_the_command_accepts(self):
        for c in commands():
            with self.subTest(command=c):
                text = run(c, "--help").stdout
                missing = sorted(o for o in accepted_options(c) if not names_option(text, o))
                self.assertEqual(missing, [], f"`wheelset {c} --help` does not name these options it accepts")

    def test_design_commands_name_their_variables_and_outputs(self):
        for c in DESIGN_COMMANDS:
            with self.subTest(command=c):
                text = run(c, "--help").stdout
                self.assertIn("wheelset outputs", text)
                for field in ("crown_position_m", "guidance_stiffness_n_m", "coupling_damping_degree", "seed"):
                    self.assertIn(field, text)

    def test_an_unknown_option_is_refused_naming_the_accepted_ones(self):
        # The check above relies on this refusal listing the options.
        p = run("modes", UNKNOWN, "1")
        self.assertEqual(p.returncode, 2)
        self.assertIn("--modes", p.stderr)


if __name__ == "__main__":
    unittest.main()
