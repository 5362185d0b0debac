"""Command line: zenith-report RESULTS_DIR [--case NAME ...].

RESULTS_DIR is a `zenith-bench run` results folder (a campaign page and one page per case) or a
`zenith-bench replay --out` folder (summary.json with a "replay" object: one replay page).
"""
import argparse
import pathlib
import sys

from . import case_report, loaders, pages, replay

EXIT_OK, EXIT_INTERNAL, EXIT_INPUT = 0, 1, 2


def parse_args(argv):
    parser = argparse.ArgumentParser(
        prog="zenith-report",
        description="Writes the offline HTML report of a zenith-bench results folder: "
                    "RESULTS_DIR/report.html and RESULTS_DIR/<case>/report.html; of a "
                    "zenith-bench replay folder: RESULTS_DIR/report.html, the replay page.")
    parser.add_argument("results_dir", metavar="RESULTS_DIR", type=pathlib.Path)
    parser.add_argument("--case", metavar="NAME", nargs="+", action="extend", default=[],
                        help="only (re)write these cases' pages; the campaign page lists all")
    return parser.parse_args(argv)


def safe_folder_name(name):
    # Case names become folders: never let one point outside RESULTS_DIR.
    return name not in ("", ".", "..") and "/" not in name and "\\" not in name


def write(path, text):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")


def write_case(results_dir, case, time_mode):
    """Writes the case page; returns the number of problems of ours (unwritable page, plot bug)."""
    if not safe_folder_name(case.name):
        loaders.warn(f"case name {case.name!r} is not a folder name: no case page")
        return 0
    folder = results_dir / case.name
    data = case_report.build(folder, time_mode)
    try:
        write(folder / "report.html", pages.case_page(case, data))
    except OSError as e:
        loaders.warn(f"{folder / 'report.html'}: cannot write: {e}")
        return data.internal_errors + 1
    return data.internal_errors


def write_replay(results_dir, replay_summary):
    data = replay.build(results_dir, replay_summary)
    path = results_dir / "report.html"
    try:
        write(path, pages.replay_page(data))
    except OSError as e:
        loaders.warn(f"{path}: cannot write: {e}")
        return EXIT_INTERNAL
    print(f"zenith-report: wrote {path} (replay: {pages.replay_verdict(data.comparison)})")
    if data.internal_errors:
        loaders.warn(f"{data.internal_errors} plot problem(s), see above")
        return EXIT_INTERNAL
    return EXIT_OK


def main(argv=None):
    args = parse_args(argv)
    try:
        doc = loaders.read_summary_doc(args.results_dir)
        replay_summary = loaders.replay_of(doc)
        if replay_summary is not None:
            if args.case:
                raise loaders.InputError(f"{args.results_dir / 'summary.json'}: a replay "
                                         "folder has no cases (--case)")
            return write_replay(args.results_dir, replay_summary)
        cases, extras = loaders.read_summary(args.results_dir, doc)
    except loaders.InputError as e:
        loaders.warn(str(e))
        return EXIT_INPUT
    names = [c.name for c in cases]
    unknown = [n for n in args.case if n not in names]
    if unknown:
        loaders.warn(f"{args.results_dir / 'summary.json'}: no case {', '.join(unknown)} "
                     f"(cases: {', '.join(names) or 'none'})")
        return EXIT_INPUT
    selected = [c for c in cases if not args.case or c.name in args.case]
    failures = sum(write_case(args.results_dir, c, c.extra_text.get("time")) for c in selected)
    linked = {c.name for c in cases if safe_folder_name(c.name)
              and (args.results_dir / c.name / "report.html").is_file()}
    campaign = args.results_dir / "report.html"
    try:
        write(campaign, pages.campaign_page(args.results_dir, cases, extras, linked))
    except OSError as e:
        loaders.warn(f"{campaign}: cannot write: {e}")
        return EXIT_INTERNAL
    print(f"zenith-report: wrote {campaign} and the pages of {len(selected)} case(s)")
    if failures:
        loaders.warn(f"{failures} page or plot problem(s), see above")
        return EXIT_INTERNAL
    return EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
