"""Sub-commands of the ``aeroshell`` CLI (one module each)."""
