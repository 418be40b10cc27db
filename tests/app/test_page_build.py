"""The server's cache of Bokeh's property defaults (app.page.cache_bokeh_defaults):
the page serialises to the same JSON as with Bokeh's own computation, a theme still
overrides, and a mutable default is still new for every model."""

import pytest
from bokeh.core.property import bases, descriptors
from bokeh.document import Document
from bokeh.models import Plot, Title
from bokeh.themes import Theme
from panel.io.state import set_curdoc

from app.page import cache_bokeh_defaults
from canonical import canonical


def _page_json(built_page):
    with built_page() as (doc, _, _), set_curdoc(doc):
        return canonical(doc.to_json().content)[0]


@pytest.fixture
def cached():
    cache_bokeh_defaults()
    cache_bokeh_defaults()  # idempotent: one wrapper
    assert bases.Property.themed_default.original.__name__ == "themed_default"
    assert not getattr(bases.Property.themed_default.original, "_sph1d_cached", False)
    return bases.Property.themed_default


def test_the_page_serialises_the_same_with_the_cache(cached, monkeypatch, built_page):
    with_cache = _page_json(built_page)
    monkeypatch.setattr(bases.Property, "themed_default", cached.original)
    monkeypatch.setattr(descriptors.PropertyDescriptor, "_get_default", descriptors.PropertyDescriptor._get_default.original)
    plain, again = _page_json(built_page), _page_json(built_page)
    assert plain == again  # the canonical form is a fair comparison
    assert len(with_cache) > 100_000 and with_cache == plain


def test_a_theme_still_overrides_and_a_mutable_default_is_new_per_model(cached):
    assert Title().text_font_size == "13px"  # Bokeh's default, now kept
    doc = Document()
    doc.theme = Theme(json={"attrs": {"Title": {"text_font_size": "30px"}}})
    themed = Title()
    doc.add_root(Plot(title=themed))
    assert themed.text_font_size == "30px" and Title().text_font_size == "13px"
    a, b = Plot(), Plot()
    assert a.renderers == [] and a.renderers is not b.renderers
    a.renderers.append(Title())
    assert b.renderers == [] and Plot().renderers == []
