// The API: the server's --token (from this page's ?token=) and body types.

export const token = new URLSearchParams(location.search).get("token");
export function api(path, options = {}) {
  const headers = { ...(options.headers || {}) };
  if (token) headers.Authorization = "Bearer " + token;
  return fetch(path, { ...options, headers });
}
export const postJson = (path, body) => api(path, { method: "POST", body, headers: { "Content-Type": "application/json" } });
