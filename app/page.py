"""Putting a built page into a session's document cheaply."""


def serve_page(page, doc, title=None):
    """``page.server_doc(doc)`` with the document's model index rebuilt once.

    Panel's template adds its roots one by one and Bokeh walks every model of
    the document again after each (Document.models.recompute); held in one
    freeze, the walk runs once at the end."""
    with doc.models.freeze():
        page.server_doc(doc, title=title)
    return doc
