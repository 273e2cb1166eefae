"""The ``pitchroll`` command line: parse, call the library, print.

Every bad input ends with one line ``pitchroll: error: ...`` on stderr and exit
status 2, never a traceback; a reader of stdout that goes away (``| head -1``) ends the
command quietly (status 141, as SIGPIPE would); warnings (bridged gaps, resampling) are printed as
``pitchroll: warning: ...``. Heavy modules are imported inside the commands so
that ``--help`` starts fast.

Each command lives in its own module ``pitchroll.cli.<name>`` exposing ``command`` (a click
command or group); :func:`command_modules` finds them, so a new command is one new file here.
Modules whose names start with ``_`` (the shared options, ``_common``) and helper modules
without ``command`` (the whole-vehicle halves called by ``analyze`` and ``sweep``) are not
commands.
"""

from __future__ import annotations

import os
import signal
import sys
import threading


def _interrupted_while_starting(signum: int, frame: object) -> None:  # pragma: no cover
    """Ctrl-C while the command line starts (numpy, click and the commands importing):
    nothing has been opened or written yet, so one line and exit status 130, at once."""
    os.write(2, b"pitchroll: interrupted\n")
    os._exit(130)


#: The interrupt handler in force before this module was imported; given back once the
#: imports below are done (a command then gets KeyboardInterrupt, its one line and its
#: clean-up: handle_errors in _common).
_PREVIOUS_SIGINT: object = None
if threading.current_thread() is threading.main_thread():
    _previous = signal.getsignal(signal.SIGINT)
    if _previous is signal.default_int_handler:  # not when a caller installed its own
        _PREVIOUS_SIGINT = signal.signal(signal.SIGINT, _interrupted_while_starting)

import importlib  # noqa: E402
import pkgutil  # noqa: E402
from typing import Any  # noqa: E402

import click  # noqa: E402

#: click's "no arguments: here is the help" error (click >= 8.2); a class no error is of before.
_NO_ARGS_IS_HELP: type[click.UsageError] = getattr(
    click.exceptions, "NoArgsIsHelpError", type("_Never", (click.UsageError,), {}))


class _Group(click.Group):
    """A click group whose usage errors (unknown option, bad choice, missing argument) are one
    ``pitchroll: error: ...`` line with exit status 2, like every other bad input."""

    def main(
        self, args: Any = None, prog_name: str | None = None, complete_var: str | None = None,
        standalone_mode: bool = True, **extra: Any,
    ) -> Any:
        run = super().main
        if not standalone_mode:
            return run(args, prog_name, complete_var, standalone_mode=False, **extra)
        return self._standalone(run, args, prog_name, complete_var, **extra)

    def _standalone(self, run: Any, args: Any, prog_name: str | None,
                    complete_var: str | None, **extra: Any) -> Any:
        previous_hook = sys.unraisablehook
        sys.unraisablehook = _interrupt_not_ignored
        try:
            code = run(args, prog_name, complete_var, standalone_mode=False, **extra)
            sys.stdout.flush()  # a reader gone shows here, not in Python's flush at exit
        except BrokenPipeError:
            from pitchroll.cli._common import quiet_broken_pipe

            quiet_broken_pipe()
        except OSError as exc:  # writing what click prints itself (--help, --version)
            from pitchroll.cli._common import fail, stdout_failure

            line = stdout_failure(exc)
            if line is None:
                raise
            fail(line)
        except _NO_ARGS_IS_HELP as exc:  # `pitchroll`, `pitchroll vehicle`: the help, as click
            exc.show()  # prints it (on stderr, exit status 2), not squeezed into one line
            sys.exit(exc.exit_code)
        except click.UsageError as exc:
            where = f" (see '{exc.ctx.command_path} --help')" if exc.ctx is not None else ""
            click.echo(f"pitchroll: error: {' '.join(exc.format_message().split())}{where}",
                       err=True)
            sys.exit(2)
        except click.ClickException as exc:
            click.echo(f"pitchroll: error: {exc.format_message()}", err=True)
            sys.exit(exc.exit_code)
        except click.Abort:
            click.echo("pitchroll: aborted", err=True)
            sys.exit(130)
        finally:
            sys.unraisablehook = previous_hook
        sys.exit(code if isinstance(code, int) else 0)


def _interrupt_not_ignored(unraisable: Any) -> None:
    """A Ctrl-C that lands in a garbage-collector callback or a ``__del__`` is "ignored" by
    Python, which prints its traceback and carries on: raised again at once instead, where the
    command can say it in one line (handle_errors)."""
    if unraisable.exc_type is not None and issubclass(unraisable.exc_type, KeyboardInterrupt):
        # sent again from another thread, a moment later, so that it lands after this hook,
        # in the command's code (raised here, it would be "ignored" again)
        threading.Thread(target=_interrupt_again, daemon=True).start()
        return
    sys.__unraisablehook__(unraisable)


def _interrupt_again() -> None:
    import time

    time.sleep(0.05)
    os.kill(os.getpid(), signal.SIGINT)


def run() -> None:
    """The program (``pitchroll``, ``python -m pitchroll``): :func:`main`, then Ctrl-C ignored
    while Python shuts down. The command is done and has said so; an interrupt in the
    interpreter's shutdown printed a traceback ("Exception ignored in ...") or ended the
    process silently with status 130 (issue 21)."""
    try:
        main()
    finally:
        if threading.current_thread() is threading.main_thread():
            signal.signal(signal.SIGINT, signal.SIG_IGN)


def command_modules() -> dict[str, click.Command]:
    """Every command of the package: ``{module name: its command}``, in module-name order.

    Each public module of the ``pitchroll.cli`` package (every folder of its ``__path__``) that
    exposes a click ``command``; modules starting with ``_`` and modules without ``command``
    are skipped. Only the command modules are imported (click and the shared
    options), so ``pitchroll --help`` stays fast.
    """
    found: dict[str, click.Command] = {}
    for info in sorted(pkgutil.iter_modules(__path__), key=lambda m: m.name):
        if info.name.startswith("_"):
            continue
        module = importlib.import_module(f"{__name__}.{info.name}")
        command = getattr(module, "command", None)
        if isinstance(command, click.Command):
            found[info.name] = command
    return found


@click.group(cls=_Group, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="pitchroll")
def main() -> None:
    """Dynamic tire forces of heavy vehicles on pavements (two-contact pitch/roll model)."""
    from pitchroll.base.caches import plot_config_folder

    plot_config_folder()  # no notice of matplotlib's on stderr when HOME is not writable


for _command in command_modules().values():
    main.add_command(_command)

if _PREVIOUS_SIGINT is not None:  # the imports are done: Ctrl-C is KeyboardInterrupt again
    signal.signal(signal.SIGINT, _PREVIOUS_SIGINT)  # type: ignore[arg-type]
