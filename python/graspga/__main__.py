"""python3 -m graspga batch|manifest ...: what `graspga batch` and `graspga manifest` run."""
import sys


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if argv and argv[0] == "batch":
        from .batch import main as run
    elif argv and argv[0] == "manifest":
        from .manifest import main as run
    else:
        print("usage: graspga batch MANIFEST --out results.jsonl [...] | graspga manifest FOLDER... --out "
              "manifest.jsonl [...]", file=sys.stderr)
        return 2
    return run(argv[1:])


if __name__ == "__main__":
    sys.exit(main())
