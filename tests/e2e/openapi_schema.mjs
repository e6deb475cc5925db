// ajv's JSON Schema 2020-12 dialect over the server's OpenAPI 3.1 document: its schemas are
// 2020-12 as they stand, so nothing is translated. The tests add one thing, strictness: every
// documented object is closed, so a property the server sends but the document does not name is
// an error, not silently allowed.
//
//   const validator = await openapiValidator(doc);
//   validator.validate('SessionView', body)  → [] or a list of ajv error strings
//   await documentErrors(doc)  → [] when the document itself is valid OpenAPI 3.1
import { createRequire } from 'node:module';
import { pathToFileURL } from 'node:url';

const require = createRequire(new URL('../../web/package.json', import.meta.url));
const Ajv2020 = require('ajv/dist/2020').default;

const PREFIX = '#/components/schemas/';

// The schema with unevaluatedProperties: false on each object that does not say otherwise. `open`
// leaves the top level unclosed (for a schema used inside an allOf, whose parent closes the union).
function closed(schema, { open = false } = {}) {
  if (Array.isArray(schema)) return schema.map((s) => closed(s));
  if (schema === null || typeof schema !== 'object') return schema;
  const out = {};
  for (const [key, value] of Object.entries(schema)) {
    if (key === 'properties') out.properties = Object.fromEntries(Object.entries(value).map(([k, v]) => [k, closed(v)]));
    else if (key === 'allOf') out.allOf = value.map((s) => (s.$ref ? { $ref: `${s.$ref}__open` } : closed(s, { open: true })));
    else out[key] = closed(value);
  }
  if (!open && (out.properties || out.allOf) && !('additionalProperties' in out)) out.unevaluatedProperties = false;
  return out;
}

export function openapiValidator(doc) {
  const schemas = {};
  for (const [name, schema] of Object.entries(doc.components.schemas)) {
    schemas[name] = closed(schema);
    schemas[`${name}__open`] = closed(schema, { open: true });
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
      const check = ajv.compile(closed(schema));
      return check(value) ? [] : check.errors.map((e) => `${e.instancePath || '/'} ${e.message}`);
    },
  };
}

/** The document against the OpenAPI 3.1 specification's own schema (@seriousme/openapi-schema-validator). */
export async function documentErrors(doc) {
  const { Validator } = await import(pathToFileURL(require.resolve('@seriousme/openapi-schema-validator')).href);
  const result = await new Validator().validate(structuredClone(doc));
  return result.valid ? [] : [].concat(result.errors);
}
