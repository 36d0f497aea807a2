"""codegen: derived relations -> JSON IR -> logic-free Jinja2 templates -> C."""
