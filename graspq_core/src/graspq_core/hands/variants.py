"""Parameterised hand variants for design sweeps (thesis 6.5).

A hand's YAML may name design parameters in a ``parameters:`` section; each parameter is a list of
*edits*, every edit setting one number of the URDF (or of the YAML) to ``offset + scale * value``::

    parameters:
      thumb_cmc_deg:                  # name used on the command line
        default: 0                    # value of the shipped model
        unit: deg
        range: [-90, 90]              # optional bounds, checked
        edits:
          - {joint: thumb_opp_joint, field: rpy, index: 2, scale: 0.0174533}

Edit targets:

``{joint: J, field: xyz|rpy, index: i}``
    a component of joint J's ``<origin>``;
``{joint: J, field: lower|upper}``
    a limit of joint J;
``{link: L, field: xyz|rpy|box|radius|length, index: i, element: collision|visual|inertial,
nth: k}``
    the origin or geometry of the ``nth`` (default 0) element of link L; without ``element`` the
    edit applies to both the visual and the collision element;
``{yaml: dotted.path}``
    a number of the hand's YAML, e.g. ``fingers.thumb.tip.0`` (list items by index).

:func:`make_variant` writes a new hand folder (edited ``hand.urdf`` + ``hand.yaml``, a unique
``name``) that :func:`graspq_core.hands.load_hand` loads like any other. Variants keep the base
hand's ``constants`` (``area_max``, ``volume_max``) so that QB2 and QC2 of all the designs of one
sweep share one scale.
"""

import copy
import math
import xml.etree.ElementTree as ET
from pathlib import Path

import yaml

from graspq_core.errors import InputError

ORIGIN_FIELDS = ('xyz', 'rpy')
GEOMETRY_FIELDS = ('box', 'radius', 'length')


def hand_parameters(hand):
    """The design parameters a hand declares.

    Parameters
    ----------
    hand : HandModel

    Returns
    -------
    dict name -> dict (``default``, ``unit``, ``range``, ``edits``)
    """
    params = hand.description.get('parameters') or {}
    if not isinstance(params, dict):
        raise InputError(f'hand {hand.name}: parameters must be a mapping name -> spec')
    return params


def _set_component(text, index, value, count):
    parts = (text or ' '.join(['0'] * count)).split()
    if index is None:
        index = 0
    if not 0 <= int(index) < len(parts):
        raise InputError(f'edit index {index} is outside a {len(parts)}-vector')
    parts[int(index)] = f'{value:.10g}'
    return ' '.join(parts)


def _origin(element):
    origin = element.find('origin')
    if origin is None:
        origin = ET.SubElement(element, 'origin')
    return origin


def _apply_joint(root, edit, value):
    name = edit['joint']
    joint = root.find(f"joint[@name='{name}']")
    if joint is None:
        raise InputError(f'edit names unknown joint {name!r}')
    field = edit.get('field')
    if field in ORIGIN_FIELDS:
        origin = _origin(joint)
        origin.set(field, _set_component(origin.get(field), edit.get('index'), value, 3))
    elif field in ('lower', 'upper'):
        limit = joint.find('limit')
        if limit is None:
            raise InputError(f'joint {name!r} has no <limit> to edit')
        limit.set(field, f'{value:.10g}')
    else:
        raise InputError(f'joint edit field must be xyz, rpy, lower or upper, not {field!r}')


def _apply_link(root, edit, value):
    name = edit['link']
    link = root.find(f"link[@name='{name}']")
    if link is None:
        raise InputError(f'edit names unknown link {name!r}')
    kinds = [edit['element']] if 'element' in edit else ['visual', 'collision']
    field = edit.get('field')
    nth = int(edit.get('nth', 0))
    for kind in kinds:
        elements = link.findall(kind)
        if nth >= len(elements):
            raise InputError(f'link {name!r} has no {kind} element number {nth}')
        element = elements[nth]
        if field in ORIGIN_FIELDS:
            origin = _origin(element)
            origin.set(field, _set_component(origin.get(field), edit.get('index'), value, 3))
        elif field in GEOMETRY_FIELDS and kind != 'inertial':
            shape = element.find('geometry/' + ('box' if field == 'box' else '*'))
            if shape is None:
                raise InputError(f'link {name!r} {kind} has no geometry for field {field!r}')
            if field == 'box':
                shape.set('size', _set_component(shape.get('size'), edit.get('index'), value, 3))
            else:
                shape.set(field, f'{value:.10g}')
        else:
            raise InputError(f'link edit field {field!r} does not apply to {kind}')


def _apply_yaml(description, edit, value):
    keys = str(edit['yaml']).split('.')
    node = description
    try:
        for key in keys[:-1]:
            node = node[int(key)] if isinstance(node, list) else node[key]
        last = int(keys[-1]) if isinstance(node, list) else keys[-1]
        node[last]  # the target must exist
        node[last] = float(value)
    except (KeyError, IndexError, ValueError, TypeError):
        raise InputError(f'YAML edit path {edit["yaml"]!r} does not name a number') from None


def variant_name(base, values):
    """Unique hand name of a variant, e.g. ``sah+thumb_cmc_deg=15``."""
    return base + ''.join(f'+{k}={v:g}' for k, v in sorted(values.items()))


def make_variant(hand, values, cache_dir):
    """Write a variant of a hand with some design parameters changed.

    Parameters
    ----------
    hand : HandModel or str, the base hand (name or folder)
    values : dict parameter name -> float, in the parameter's unit
    cache_dir : str or Path, where the variant folder is written (created)

    Returns
    -------
    Path of the variant folder (holding ``hand.urdf`` and ``hand.yaml``)
    """
    from graspq_core.hands import load_hand
    hand = load_hand(hand)
    params = hand_parameters(hand)
    for name, value in values.items():
        if name not in params:
            known = ', '.join(sorted(params)) or 'none'
            raise InputError(f'hand {hand.name} has no design parameter {name!r} (known: {known})')
        value = float(value)
        if not math.isfinite(value):
            raise InputError(f'parameter {name} must be a finite number')
        bounds = params[name].get('range')
        if bounds is not None and not float(bounds[0]) <= value <= float(bounds[1]):
            raise InputError(f'parameter {name}={value:g} is outside its range '
                             f'[{bounds[0]}, {bounds[1]}]')
    base = hand.description.get('variant_of', hand.name)
    all_values = dict(hand.description.get('parameter_values') or {})
    all_values.update({k: float(v) for k, v in values.items()})
    name = variant_name(base, all_values)
    tree = ET.parse(hand.urdf_path)
    root = tree.getroot()
    description = copy.deepcopy(hand.description)
    for pname, value in values.items():
        for edit in params[pname].get('edits', []):
            target = float(edit.get('offset', 0.0)) + float(edit.get('scale', 1.0)) * float(value)
            if 'joint' in edit:
                _apply_joint(root, edit, target)
            elif 'link' in edit:
                _apply_link(root, edit, target)
            elif 'yaml' in edit:
                _apply_yaml(description, edit, target)
            else:
                raise InputError(f'parameter {pname}: an edit needs joint, link or yaml')
    folder = Path(cache_dir) / name
    folder.mkdir(parents=True, exist_ok=True)
    root.insert(0, ET.Comment(f' generated by graspq: {name}, a variant of {base} '))
    tree.write(folder / 'hand.urdf', encoding='unicode', xml_declaration=True)
    description.update(name=name, urdf='hand.urdf', variant_of=base, parameter_values=all_values,
                       title=f'{description.get("title", base)} ({name[len(base) + 1:]})')
    (folder / 'hand.yaml').write_text(
        f'# generated by graspq from {hand.urdf_path.parent}; edit the base hand instead\n'
        + yaml.safe_dump(description, sort_keys=False))
    return folder


def parse_range(text):
    """``NAME=START:STOP:STEP`` (STOP included) or ``NAME=V1,V2,...`` -> (name, list of float)."""
    if '=' not in text:
        raise InputError(f'--param {text!r}: expected NAME=START:STOP:STEP or NAME=V1,V2')
    name, spec = text.split('=', 1)
    name = name.strip()
    try:
        if ':' in spec:
            parts = [float(p) for p in spec.split(':')]
            if len(parts) != 3:
                raise ValueError
            start, stop, step = parts
            if step <= 0 or stop < start:
                raise InputError(f'--param {text!r}: need STEP > 0 and STOP >= START')
            count = int(math.floor((stop - start) / step + 1e-9)) + 1
            values = [start + i * step for i in range(count)]
        else:
            values = [float(p) for p in spec.split(',') if p.strip()]
    except ValueError:
        raise InputError(f'--param {text!r}: values must be numbers') from None
    if not name or not values:
        raise InputError(f'--param {text!r}: empty name or no values')
    return name, [round(v, 10) for v in values]
