// What the page knows about the server and the caller (GetModelInfo), loaded once per token.
import {api} from './api.js';
import {setKnownUnits} from './format.js';

let info = null;
let pending = null;

export function loadModelInfo({force = false} = {}) {
  if (force) { info = null; pending = null; }
  if (!pending) {
    pending = api.modelInfo().then((r) => {
      info = r;
      setKnownUnits(r.outputs);
      return r;
    }, (e) => {
      pending = null;  // a later call (after a token is saved) tries again
      throw e;
    });
  }
  return pending;
}

export function modelInfo() {
  return info;
}

// The caller: {name, role}; an older server without the fields (or an open store) acts as admin.
export function caller() {
  return {name: info?.caller_name || '', role: info?.caller_role || 'admin'};
}
