#!/usr/bin/env python3
"""Checks the #anchors of the links between the pages of a built manual (mkdocs build -d SITE).

    scripts/check_site_anchors.py SITE

MkDocs 1.4's --strict fails on a link to a page that does not exist but not on one to a
heading that does not (docs/concepts.md#verdict for #verdicts); this reads every page of the
built site and fails, naming the page and the link, when a link's anchor is no id of its
target page. .ci/run runs it after mkdocs build. Standard library only.
"""
import html
import pathlib
import re
import sys


def main():
    site = pathlib.Path(sys.argv[1]).resolve()
    pages = {p: p.read_text(errors="replace") for p in site.rglob("*.html")}
    ids = {p: set(re.findall(r'\bid="([^"]+)"', text)) for p, text in pages.items()}
    broken = []
    for page, text in pages.items():
        for href in re.findall(r'\bhref="([^"]+)"', text):
            href = html.unescape(href)
            if re.match(r"[a-z]+:", href) or "#" not in href:
                continue
            path, anchor = href.split("#", 1)
            target = (page.parent / path).resolve() if path else page
            if target.is_dir():
                target = target / "index.html"
            if anchor and target in ids and anchor not in ids[target]:
                broken.append(f"{page.relative_to(site)}: {href}")
    for line in broken:
        print(f"no such anchor: {line}", file=sys.stderr)
    print(f"{len(pages)} pages, {len(broken)} broken anchors")
    return 1 if broken else 0


if __name__ == "__main__":
    sys.exit(main())
