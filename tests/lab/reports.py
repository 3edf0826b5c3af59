"""What every lab test's report.html must be: standalone (figures embedded, no links), led by
the test's main numbers, its config in config units."""

import re
from html.parser import HTMLParser
from pathlib import Path


class _Refs(HTMLParser):
    def __init__(self):
        super().__init__()
        self.img, self.refs = [], []

    def handle_starttag(self, tag, attrs):
        for name, value in attrs:
            if tag == "img" and name == "src":
                self.img.append(value)
            elif name in ("href", "src", "data", "srcset"):
                self.refs.append(value)


def check_report(folder: Path, first: str, config_line: str) -> str:
    """Check ``folder/report.html``; ``first``: the headline's first quantity, shown before
    any figure; ``config_line``: a line of the config shown in its units. Returns the HTML."""
    html = (folder / "report.html").read_text()
    refs = _Refs()
    refs.feed(html)
    assert len(refs.img) == len(list(folder.glob("*.png"))) > 0
    assert all(src.startswith("data:image/png;base64,") for src in refs.img)
    assert refs.refs == []
    headline = html.index('<table class="headline">')
    assert html.index(first, headline) < html.index("<img")
    config = re.sub(r"&#34;", '"', html[html.index("Resolved config") :])
    assert config_line in config
    return html
