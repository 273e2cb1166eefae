"""``python -m pitchroll``: the command line."""

from pitchroll.cli import run

if __name__ == "__main__":
    run()
