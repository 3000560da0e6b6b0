"""XML parsing with defusedxml only: no DTDs, no entity declarations, no external references.

Annotation files never need a DTD, so any DOCTYPE is refused outright (which also stops the
"billion laughs" entity expansion and external entities before they are read). Elements may
nest at most `MAX_XML_DEPTH` deep: ELAN and ANVIL files nest about six deep, and a document
nested a thousand deep would make every recursive walk of the tree (ElementTree's `tostring`
among them) fail.
"""

from __future__ import annotations

import re
from xml.etree.ElementTree import Element, ParseError

import defusedxml.ElementTree as DefusedET
from defusedxml.common import (
    DefusedXmlException,
    DTDForbidden,
    EntitiesForbidden,
    ExternalReferenceForbidden,
)

from nova.corpus.errors import MalformedXmlError, UnsafeXmlError

MAX_XML_DEPTH = 32
"""Deepest element nesting accepted in an annotation file (ELAN and ANVIL need about six)."""


def parse_xml(text: str, what: str) -> Element:
    """Parse decoded XML text into its root element.

    Raises UnsafeXmlError for a DTD, entity or external reference and MalformedXmlError (with
    line and column) for text that is not well-formed, e.g. a truncated file.
    """
    try:
        root: Element = DefusedET.fromstring(
            text, forbid_dtd=True, forbid_entities=True, forbid_external=True
        )
    except DTDForbidden:
        construct, found = _dtd_content(text)
        raise UnsafeXmlError(
            f"The {what} contains a document type declaration (<!DOCTYPE …>){found}. DTDs can "
            'declare entities that expand without bound ("billion laughs") or read external '
            "files, so they are refused; remove the DOCTYPE (annotation files do not need it).",
            construct=construct,
        ) from None
    except EntitiesForbidden:
        raise UnsafeXmlError(
            f"The {what} declares XML entities, which are refused (entity expansion attacks); "
            "remove the entity declarations.",
            construct="entity",
        ) from None
    except ExternalReferenceForbidden:
        raise UnsafeXmlError(
            f"The {what} references an external resource, which is refused; remove the "
            "external reference.",
            construct="external-reference",
        ) from None
    except DefusedXmlException as error:
        raise UnsafeXmlError(
            f"The {what} uses a refused XML construct ({type(error).__name__})."
        ) from None
    except ParseError as error:
        line, column = error.position
        raise MalformedXmlError(
            f"The {what} is not well-formed XML: {_reason(error)} at line {line}, column "
            f"{column + 1}. A truncated upload or an unsaved edit looks like this.",
            line=line,
            column=column + 1,
        ) from None
    except RecursionError:
        raise MalformedXmlError(f"The {what} nests elements too deeply to be read.") from None
    depth = element_depth(root)
    if depth > MAX_XML_DEPTH:
        raise UnsafeXmlError(
            f"The {what} nests elements {depth} deep; annotation files nest about six deep and "
            f"at most {MAX_XML_DEPTH} levels are read. Flatten the document.",
            construct="deep-nesting",
            limit=MAX_XML_DEPTH,
        )
    return root


def element_depth(root: Element) -> int:
    """How deep elements nest below and including `root` (an explicit stack: no recursion)."""
    deepest, stack = 0, [(root, 1)]
    while stack:
        element, depth = stack.pop()
        deepest = max(deepest, depth)
        stack.extend((child, depth + 1) for child in element)
    return deepest


_ENTITY = re.compile(r"<!ENTITY\s+%?\s*[\w.-]+\s+(SYSTEM|PUBLIC)?", re.IGNORECASE)


def _dtd_content(text: str) -> tuple[str, str]:
    """What the refused DTD holds: ('dtd' | 'entity' | 'external-entity', description)."""
    declarations = _ENTITY.findall(text[:100_000])
    if not declarations:
        return "dtd", ""
    external = sum(1 for keyword in declarations if keyword)
    if external:
        return (
            "external-entity",
            f" declaring {external} external entit{'y' if external == 1 else 'ies'}",
        )
    return "entity", f" declaring {len(declarations)} entities"


def _reason(error: ParseError) -> str:
    message = str(error)
    return message.split(":", 1)[0] if ":" in message else message
