// Turns the server's OpenAPI 3.0 document into JSON Schema (2020-12) that ajv validates with,
// closing every documented object so a property the server sends but the document does not
// name is an error, not silently allowed.
//
//   const validator = await openapiValidator(doc);
//   validator.validate('SessionView', body)  → [] or a list of ajv error strings
import { createRequire } from 'node:module';

const require = createRequire(new URL('../../web/package.json', import.meta.url));
const Ajv2020 = require('ajv/dist/2020').default;

const PREFIX = '#/components/schemas/';

// OpenAPI 3.0 keywords → JSON Schema: nullable → a null alternative; exclusiveMinimum: true with
// minimum → exclusiveMinimum: number; example → dropped. `open` leaves the top level unclosed
// (for a schema used inside an allOf, whose parent closes the union instead).
function convert(schema, { open = false } = {}) {
  if (Array.isArray(schema)) return schema.map((s) => convert(s));
  if (schema === null || typeof schema !== 'object') return schema;
  const out = {};
  for (const [key, value] of Object.entries(schema)) {
    if (key === 'nullable' || key === 'example') continue;
    if (key === '$ref') out.$ref = value;
    else if (key === 'properties') out.properties = Object.fromEntries(Object.entries(value).map(([k, v]) => [k, convert(v)]));
    else if (key === 'allOf') out.allOf = value.map((s) => (s.$ref ? { $ref: `${s.$ref}__open` } : convert(s, { open: true })));
    else out[key] = convert(value);
  }
  if (schema.exclusiveMinimum === true) {
    out.exclusiveMinimum = schema.minimum;
    delete out.minimum;
  }
  if (schema.exclusiveMaximum === true) {
    out.exclusiveMaximum = schema.maximum;
    delete out.maximum;
  }
  if (!open && (out.properties || out.allOf) && !('additionalProperties' in out)) out.unevaluatedProperties = false;
  if (schema.nullable) {
    if (typeof out.type === 'string') out.type = [out.type, 'null'];
    else return { anyOf: [{ type: 'null' }, out] };
  }
  return out;
}

export function openapiValidator(doc) {
  const schemas = {};
  for (const [name, schema] of Object.entries(doc.components.schemas)) {
    schemas[name] = convert(schema);
    schemas[`${name}__open`] = convert(schema, { open: true });
  }
  const ajv = new Ajv2020({ allErrors: true, strict: false });
  ajv.addSchema({ $id: 'quadlab-openapi', components: { schemas } });
  const compiled = new Map();
  const validator = (ref) => {
    if (!compiled.has(ref)) compiled.set(ref, ajv.compile({ $ref: `quadlab-openapi${ref}` }));
    return compiled.get(ref);
  };
  return {
    /** Errors of `value` against the schema at `ref` ("#/components/schemas/X" or a name). */
    validate(ref, value) {
      const check = validator(ref.startsWith('#') ? ref : `${PREFIX}${ref}`);
      return check(value) ? [] : check.errors.map((e) => `${e.instancePath || '/'} ${e.message} ${JSON.stringify(e.params)}`);
    },
    /** Errors of `value` against an inline schema (a response's schema that is not a $ref). */
    validateInline(schema, value) {
      if (schema.$ref) return this.validate(schema.$ref, value);
      const check = ajv.compile(convert(schema));
      return check(value) ? [] : check.errors.map((e) => `${e.instancePath || '/'} ${e.message}`);
    },
  };
}
