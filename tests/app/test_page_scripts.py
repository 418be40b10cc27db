"""The page's scripts: BokehJS's WebGL bundle only when a plot draws with WebGL
(app.serving.toolkit.serve_everything_locally), checked on the page with every hidden part opened."""

import panel as pn
from packaging.version import Version
import pytest
from bokeh.document import Document
from bokeh.models import DataTable
from bokeh.plotting import figure
from bokeh.resources import Resources
from panel.io import server as panel_server
from panel.io.state import set_curdoc



def _scripts(doc):
    with set_curdoc(doc):
        bundle = panel_server.bundle_resources(doc.roots, Resources(mode="server"))
    return [str(f).split("/")[-1].split("?")[0] for f in bundle.js_files]


@pytest.fixture
def opened_page(built_page):
    """The explorer's page with every part that is built on demand built and shown."""
    with built_page() as (doc, e, page):
        with set_curdoc(doc):
            for tabs in page.select(pn.Tabs):
                for k in range(len(tabs)):
                    tabs.active = k
            e.side_by_side = True
        yield doc, page


def test_the_opened_page_draws_no_webgl_and_its_scripts_leave_that_bundle_out(opened_page):
    doc, page = opened_page
    assert page.select(pn.Tabs)[0].active == 3
    assert list(doc.select({"type": DataTable})) == [] and len(doc.models) > 400  # every hidden part built
    scripts = _scripts(doc)
    assert {"bokeh.min.js", "bokeh-widgets.min.js", "panel.min.js"} <= set(scripts)
    # the tables bundle stays where Panel asks for it: Panel 1.9's panel.min.js needs it to load
    assert ("bokeh-tables.min.js" in scripts) == (Version(pn.__version__) < Version("1.10"))
    assert "bokeh-gl.min.js" not in scripts


def test_a_page_with_a_webgl_plot_gets_the_webgl_bundle():
    doc = Document()
    doc.add_root(figure(output_backend="canvas"))
    assert "bokeh-gl.min.js" not in _scripts(doc)
    doc.add_root(figure(output_backend="webgl"))
    assert "bokeh-gl.min.js" in _scripts(doc)
