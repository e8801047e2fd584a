"""Sphinx glue for the wormsym book.

In this Jupyter Book 1 stack (Sphinx 7.4, sphinx-thebe 0.3, sphinx-togglebutton) the
inline configuration scripts of sphinx-thebe and sphinx-togglebutton are registered
twice (once with ``filename=None``, once with ``filename=""``), and the duplicated
``const THEBE_JS_URL`` is a JavaScript SyntaxError on every page. This extension drops
such duplicates from each page's script list.
"""


def _dedupe_scripts(app, pagename, templatename, context, doctree):
    files = context.get("script_files")
    if not files:
        return
    seen, out = set(), []
    for js in files:
        attrs = getattr(js, "attributes", {}) or {}
        key = (getattr(js, "filename", None) or "",
               tuple(sorted((k, str(v)) for k, v in attrs.items())))
        if key in seen:
            continue
        seen.add(key)
        out.append(js)
    context["script_files"] = out


def setup(app):
    """Register the page-context hook (runs after the extensions that add scripts)."""
    app.connect("html-page-context", _dedupe_scripts, priority=900)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
