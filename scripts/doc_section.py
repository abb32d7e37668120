"""A generated section of a document: the text between `<!-- NAME:begin` and
`<!-- NAME:end -->` is replaced (the section text carries both markers); a document without
the section gets it before `anchor`."""


def replace_section(path, name, text, anchor="## How to rerun"):
    with open(path) as f:
        doc = f.read()
    begin, end = f"<!-- {name}:begin", f"<!-- {name}:end -->\n"
    if begin in doc:
        doc = doc[:doc.index(begin)] + text + doc[doc.index(end) + len(end):]
    else:
        doc = doc.replace(anchor, text + "\n" + anchor, 1)
    with open(path, "w") as f:
        f.write(doc)
