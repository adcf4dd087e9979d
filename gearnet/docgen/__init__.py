"""The generated reference: the JSON Schema of assemblies and libraries (json_schema, what a key's
Param means in param_schema) and docs/components.md (components_doc), both from the component
registry."""
