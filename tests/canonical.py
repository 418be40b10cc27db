"""A document's JSON with what differs between two builds of the same page made uniform:
model ids (renumbered in order of appearance), Panel's counted names, and the buffers'
ids (their bytes are compared by position)."""

import json
import re

_PRIMITIVE = (bool, int, float, str, type(None))


def canonical(content, buffers=()):
    """(text, buffers): ``content`` a document's JSON (Document.to_json().content, or a
    PULL-DOC-REPLY's "doc"), ``buffers`` the reply's buffers' bytes, in order."""
    text = json.dumps(content, sort_keys=True, default=str)
    text = re.sub(r"__ref:p\d+", "__ref", text)
    text = re.sub(r"Buffer\(id='p\d+', data=<memory at 0x[0-9a-f]+>\)", "Buffer", text)
    # the ids first ("@0", "@1", ...): an id of five digits looks like a counted name
    ids = {}
    text = re.sub(r'"p\d+"', lambda m: ids.setdefault(m.group(0), f'"@{len(ids)}"'), text)
    text = re.sub(r'"([A-Za-z]+)\d{5}"', r'"\1#"', text)
    text = re.sub(r"([a-z_]+)-\d{9,}", r"\1-N", text)
    # a JS callback's tag: Panel's js_on_click names its link by the id() of a Python object
    text = re.sub(r'\[\[\d{9,}, \[null, "event:', '[[N, [null, "event:', text)
    return text, [bytes(b) for b in buffers]


def _default(name, attr):
    """Bokeh's default of property ``attr`` of the model class registered as ``name``
    (Panel's models are registered once panel.models is imported); a sentinel if unknown."""
    from bokeh.model import Model
    cls = Model.model_class_reverse_map.get(name)
    try:
        return cls.lookup(attr).property._default if cls is not None else _default
    except AttributeError:
        return _default


def without_defaults(obj):
    """A copy of a document's JSON where no model lists a number, text, boolean or null
    that is its property's default: Bokeh sends what was set, so a value set back to its
    default (a widget a query turned off, say) is sent, and means the same as none."""
    import panel.models  # noqa: F401 (registers Panel's model classes)
    if isinstance(obj, dict):
        out = {k: without_defaults(v) for k, v in obj.items()}
        attrs, name = out.get("attributes"), obj.get("name")
        if isinstance(attrs, dict) and isinstance(name, str):
            for key in [k for k, v in attrs.items() if isinstance(v, _PRIMITIVE)]:
                d = _default(name, key)
                if d is not _default and not callable(d) and type(d) is type(attrs[key]) and d == attrs[key]:
                    del attrs[key]
        return out
    if isinstance(obj, list):
        return [without_defaults(v) for v in obj]
    return obj
